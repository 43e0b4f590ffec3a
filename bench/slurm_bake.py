"""The scheduler's cost: a 12-frame 128^3 bake of examples/default.json run
by a private single-node Slurm (tests/slurm/cluster.py; `wisp farm slurm`,
2 bricks per frame, 1 CPU per task, 2 tasks at a time, then the merge job)
against one `wisp bake --frames 1-12 --threads 2` on the same 2 cores.
Wall time from the command's start until the last merged .vdb is there,
round-robin, median of the per-run ratios (target <= 1.15).  Writes
bench/RESULTS_slurm.md.  Not part of the test suite.

    /usr/bin/python3 bench/slurm_bake.py [--wisp build/wisp] [--runs 3]
"""
import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "slurm"))
import cluster  # noqa: E402

SCENE = os.path.join(ROOT, "examples", "default.json")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wisp", default=os.path.join(ROOT, "build", "wisp"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--frames", type=int, default=12)
    ap.add_argument("--res", default="128")
    args = ap.parse_args()
    why = cluster.ensure_installed()
    if why:
        print("not available: " + why)
        return 0
    wisp = os.path.abspath(args.wisp)
    work = tempfile.mkdtemp(prefix="wisp_bench_slurm_")
    rows = []
    load0 = os.getloadavg()
    c = cluster.Cluster(os.path.join(work, "cluster"))
    with c:
        for run in range(args.runs):
            d = os.path.join(work, "run%d" % run)
            os.makedirs(os.path.join(d, "single"))
            t0 = time.monotonic()
            subprocess.run([wisp, "bake", SCENE, "--res", args.res, "--frames", "1-%d" % args.frames, "--threads",
                            "2", "--quiet", "-o", os.path.join(d, "single", "cloud_####.vdb")], check=True)
            single = time.monotonic() - t0
            t0 = time.monotonic()
            subprocess.run([wisp, "farm", "slurm", "bake", SCENE, "--res", args.res, "--frames",
                            "1-%d" % args.frames, "--bricks", "2", "--cpus", "1", "-o",
                            os.path.join(d, "farm", "cloud_####.vdb"), "--dir", os.path.join(d, "jobs")],
                           check=True, env=c.env, capture_output=True)
            last = os.path.join(d, "farm", "cloud_%04d.vdb" % args.frames)
            while not (os.path.exists(last) and not c.jobs_active()):
                time.sleep(0.05)
            farm = time.monotonic() - t0
            same = all(open(os.path.join(d, "single", "cloud_%04d.vdb" % f), "rb").read() ==
                       open(os.path.join(d, "farm", "cloud_%04d.vdb" % f), "rb").read()
                       for f in range(1, args.frames + 1))
            rows.append((single, farm, farm / single, same))
            print("run %d: single %.2f s, slurm %.2f s, ratio %.3f, byte-identical %s" % (run + 1, single, farm,
                                                                                       farm / single, same))
    load1 = os.getloadavg()
    shutil.rmtree(work, ignore_errors=True)
    ratio = statistics.median(r[2] for r in rows)
    text = [
        "# The scheduler's cost: Slurm against one machine",
        "",
        "Written by `bench/slurm_bake.py` (%s, %s, %d cores; load average %.2f before, %.2f after)." % (
            time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), platform.processor() or platform.machine(),
            os.cpu_count(), load0[0], load1[0]),
        "",
        "%d frames of examples/default.json at %s^3. One machine: `wisp bake --frames 1-%d --threads 2`. "
        "Slurm: `wisp farm slurm bake --bricks 2 --cpus 1` on a private single-node cluster with the same "
        "2 cores (%d tasks, 2 at a time, then %d merge tasks after them), from the command's start until "
        "the last merged file is there." % (args.frames, args.res, args.frames, 2 * args.frames, args.frames),
        "",
        "| run | one machine | Slurm | Slurm / one machine (target <= 1.15) | byte-identical |",
        "|---|---:|---:|---:|---|",
    ]
    for i, (s, f, r, same) in enumerate(rows):
        text.append("| %d | %.2f s | %.2f s | %.3f | %s |" % (i + 1, s, f, r, "yes" if same else "NO"))
    text += ["", "Median ratio: **%.3f** (%s)." % (ratio, "met" if ratio <= 1.15 else "missed"), ""]
    open(os.path.join(HERE, "RESULTS_slurm.md"), "w").write("\n".join(text))
    print("\n".join(text))
    return 0


if __name__ == "__main__":
    sys.exit(main())
