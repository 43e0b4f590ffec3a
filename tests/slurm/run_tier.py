"""Runs the Slurm tier: installs Slurm's Debian packages when they are
missing (as scripts/dev.sh would), then pytest on the tier's tests.  Exits
77, which CTest reports as skipped, with the reason printed, only when the
packages cannot be installed here."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cluster  # noqa: E402

why = cluster.ensure_installed()
if why:
    print("slurm tier skipped: " + why)
    sys.exit(77)
sys.exit(subprocess.call([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
