"""Nothing lost: every output type written over an
existing good file by a run that fails leaves the old file byte for byte
and no stray *.tmp.* file; a full device and an unwritable folder fail
with a clear message and exit 1, except that wisp render checks its
output folder before rendering: a folder it cannot write there is bad
input, exit 2."""
import os
import stat

import pytest

from conftest import (assert_clear_message, run, small_scene, stray_temporaries, write_json)

OLD = b"the user's previous file, which must survive\n" * 50

# Each output type: the command that writes it (OUT is replaced by the
# path), and the files it writes.
KINDS = {
    "png": (["render", "SCENE", "-o", "OUT", "--quiet"], ["o.png"]),
    "pfm": (["render", "SCENE", "-o", "OUT", "--quiet"], ["o.pfm"]),
    "exr": (["render", "SCENE", "-o", "OUT", "--quiet"], ["o.exr"]),
    "df3": (["bake", "SCENE", "--res", "24", "-o", "OUT", "--quiet"], ["o.df3"]),
    "vdb": (["bake", "SCENE", "--res", "24", "-o", "OUT", "--quiet"], ["o.vdb"]),
    "pov": (["export-pov", "SCENE", "-o", "OUT", "--res", "24"], ["o.pov", "o_c.df3"]),
}


def command(kind, scene, out):
    args, _ = KINDS[kind]
    return [scene if a == "SCENE" else out if a == "OUT" else a for a in args]


def prepare(tmp, kind):
    scene = write_json(tmp / "scene.json", small_scene(width=48, height=36))
    files = [tmp / f for f in KINDS[kind][1]]
    for f in files:
        f.write_bytes(OLD)
    return scene, tmp / KINDS[kind][1][0], files


def assert_intact(files):
    for f in files:
        assert f.read_bytes() == OLD, "%s was changed by a failed run" % f


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_good_run_replaces_the_file(tmp, kind):
    # The baseline: the same command succeeds and replaces every file.
    scene, out, files = prepare(tmp, kind)
    r = run(command(kind, scene, out), timeout=60)
    assert r.rc == 0, r
    for f in files:
        assert f.read_bytes() != OLD and f.stat().st_size > 0


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_bad_input_leaves_old_file(tmp, kind):
    scene, out, files = prepare(tmp, kind)
    write_json(scene, '{"volumes": [{"model": "cloud", "params": {"octaves": 99}}]}')
    r = run(command(kind, scene, out))
    assert r.rc == 2, r
    assert_intact(files)


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_write_failing_midway_leaves_old_file(tmp, kind):
    # RLIMIT_FSIZE of 600 bytes: every write beyond it fails with EFBIG (the
    # signal is ignored), as a full disk would fail it half-way.  The old
    # files stay and the temporary is removed.  For .vdb this holds because
    # the writer serialises into memory and hands the bytes to atomic_file
    # (openvdb::io::File's own stream would hide the error).
    scene, out, files = prepare(tmp, kind)
    r = run(command(kind, scene, out), fsize=600, timeout=60)
    assert r.rc == 1, r
    assert_clear_message(r)
    assert_intact(files)
    assert not stray_temporaries(tmp)


def full_device(tmp, ext):
    """A path with the right extension that behaves as /dev/full.  As root,
    a private device node (char 1,7) in tmp: a writer that renames over its
    target as root would otherwise replace the machine's /dev/full.  As
    another user, a symbolic link to /dev/full (its folder is not writable)."""
    path = tmp / ("full." + ext)
    if os.geteuid() != 0:
        os.symlink("/dev/full", path)
        return str(path)
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(1, 7))
    except OSError:
        pytest.skip("cannot make a device node here")
    return str(path)


@pytest.mark.parametrize("kind", ["png", "pfm", "exr", "df3", "vdb"])
def test_write_to_full_device(tmp, kind):
    dev = full_device(tmp, kind)
    scene = write_json(tmp / "scene.json", small_scene())
    r = run(command(kind, scene, dev))
    assert r.rc == 1, r
    assert_clear_message(r, "no space left on device")
    # The device is still a device: nothing was renamed over it.
    assert stat.S_ISCHR(os.stat(dev).st_mode), "%s was replaced by a regular file" % dev


def unwritable_folder(tmp):
    if os.geteuid() != 0:
        d = tmp / "ro"
        d.mkdir()
        d.chmod(0o500)
        return d
    return "/proc"  # not even root may create files there


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_unwritable_folder(tmp, kind):
    scene = write_json(tmp / "scene.json", small_scene())
    folder = unwritable_folder(tmp)
    out = os.path.join(str(folder), KINDS[kind][1][0])
    r = run(command(kind, scene, out))
    # render checks the folder before it renders (bad input); the other
    # verbs find out when they write
    assert r.rc == (2 if KINDS[kind][0][0] == "render" else 1), r
    # The message names the file that could not be made (for export-pov
    # that may be a volume's df3) and is printed once.
    assert_clear_message(r, "/proc/o")
    assert len([l for l in r.err.splitlines() if l.strip()]) == 1, r
    assert not os.path.exists(out)
