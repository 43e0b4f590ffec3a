"""The Slurm tier: `wisp farm slurm` job files run by a private single-node
cluster (cluster.py) must give the files a single machine gives, byte for
byte; a failed or killed task is reported with its frame and brick and a
resubmission redoes only it; a cancel leaves no partial file and no process.

The scene is examples/default.json, whose cloud drifts with the wind
(wind_x 0.2 m/s), so every frame (time frame / 24 s) is a different grid:
the tests check that too, so a frame walk that ignored the time would fail.
"""
import os
import re
import shutil
import signal
import subprocess
import time

import pytest

import cluster

WISP = os.environ["WISP_BIN"]
SOURCE_DIR = os.environ.get(
    "WISP_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SCENE = os.path.join(SOURCE_DIR, "examples", "default.json")
RES = "128"
FRAMES = 12
BRICK_BYTES = 224 + 4 * 128 * 128 * 64  # header + half of the 128^3 floats


def wisp(*args, env=None, check=True):
    r = subprocess.run([WISP, *map(str, args)], capture_output=True, text=True, env=env, timeout=600)
    if check:
        assert r.returncode == 0, (args, r.returncode, r.stderr)
    return r


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    c = cluster.Cluster(str(tmp_path_factory.mktemp("cluster")))
    with c:
        yield c


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The 12 frames baked by one plain `wisp bake --frames` on this machine."""
    d = tmp_path_factory.mktemp("reference")
    wisp("bake", SCENE, "--res", RES, "--frames", "1-%d" % FRAMES, "-o", d / "cloud_####.vdb", "--quiet")
    return d


def frame_bytes(folder, f):
    return open(os.path.join(folder, "cloud_%04d.vdb" % f), "rb").read()


def wisp_processes(marker):
    """PIDs of processes whose command line holds marker (a test's own
    folder, so only this test's processes)."""
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cmd = open("/proc/%s/cmdline" % pid, "rb").read().decode(errors="replace")
        except OSError:
            continue
        if marker in cmd and int(pid) != os.getpid():
            out.append(int(pid))
    return out


def temporaries(*folders):
    found = []
    for folder in folders:
        for root, _, files in os.walk(folder):
            found += [os.path.join(root, f) for f in files if ".tmp." in f]
    return found


def job_ids(stdout):
    return dict(re.findall(r"^(bake|merge) job (\d+)", stdout, re.M))


def wait_job_done(slurm, job, tasks, timeout=300):
    """Waits until none of the job's tasks 1..tasks is pending or running."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        states = slurm.job_states(job)
        if sorted(states) == list(range(1, tasks + 1)) and all(s not in ("PENDING", "RUNNING", "COMPLETING", "CONFIGURING") for s, _ in states.values()):
            return states
        time.sleep(0.3)
    raise AssertionError("job %s still running after %d s: %s" % (job, timeout, slurm.job_states(job)))


def test_bake_split_by_frame_and_brick_is_byte_identical(slurm, reference, tmp_path):
    out, jobs = tmp_path / "out", tmp_path / "jobs"
    r = wisp("farm", "slurm", "bake", SCENE, "--res", RES, "--frames", "1-%d" % FRAMES, "--bricks", 2,
             "--cpus", 1, "-o", out / "cloud_####.vdb", "--dir", jobs, env=slurm.env)
    ids = job_ids(r.stdout)
    assert set(ids) == {"bake", "merge"}, r.stdout
    assert "24 tasks" in r.stdout and "after %s" % ids["bake"] in r.stdout, r.stdout
    assert slurm.wait_idle(600), slurm.jobs_active()
    bake = slurm.job_states(ids["bake"])
    merge = slurm.job_states(ids["merge"])
    assert sorted(bake) == list(range(1, 2 * FRAMES + 1)) and all(s == ("COMPLETED", "0:0") for s in bake.values()), bake
    assert sorted(merge) == list(range(1, FRAMES + 1)) and all(s == ("COMPLETED", "0:0") for s in merge.values()), merge
    for f in range(1, FRAMES + 1):
        assert frame_bytes(out, f) == frame_bytes(reference, f), "frame %d differs from the single bake" % f
    # The frames are different grids (the wind moves the cloud): the time is walked.
    assert len({frame_bytes(reference, f) for f in range(1, FRAMES + 1)}) == FRAMES
    assert os.listdir(jobs / "bricks") == [] and temporaries(out, jobs) == []
    st = wisp("farm", "slurm", "status", jobs, env=slurm.env).stdout
    assert "frames: %d done, 0 running, 0 pending, 0 failed, 0 missing" % FRAMES in st, st


def test_the_same_job_files_run_without_slurm(reference, tmp_path):
    """bash JOBFILE TASK per task, no scheduler: the same bytes."""
    out, jobs = tmp_path / "out", tmp_path / "jobs"
    wisp("farm", "slurm", "bake", SCENE, "--res", RES, "--frames", "2-4", "--bricks", 2, "--cpus", 2,
         "-o", out / "cloud_####.vdb", "--dir", jobs, "--no-submit")
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLURM_")}
    for task in range(1, 7):
        subprocess.run(["bash", str(jobs / "bake.sh"), str(task)], check=True, env=env, capture_output=True)
    for task in range(1, 4):
        subprocess.run(["bash", str(jobs / "merge.sh"), str(task)], check=True, env=env, capture_output=True)
    for f in (2, 3, 4):
        assert frame_bytes(out, f) == frame_bytes(reference, f)
    # A second run finds every output done and rewrites nothing.
    before = {f: os.stat(out / ("cloud_%04d.vdb" % f)).st_mtime_ns for f in (2, 3, 4)}
    r = subprocess.run(["bash", str(jobs / "bake.sh")], check=True, env=env, capture_output=True, text=True)
    assert r.stdout.count("is done; brick") == 6, r.stdout
    assert before == {f: os.stat(out / ("cloud_%04d.vdb" % f)).st_mtime_ns for f in (2, 3, 4)}


def test_failed_and_killed_tasks_are_reported_and_only_they_rerun(slurm, reference, tmp_path):
    out, jobs = tmp_path / "out", tmp_path / "jobs"
    # Frame 3 brick 2 (task 6) fails: a folder stands where its brick goes,
    # so the brick's rename fails (exit 1).  Frame 1 brick 1 (task 1) is
    # killed mid-bake (SIGKILL to its wisp process).
    blocker = jobs / "bricks" / "frame_0003_b2of2.wbrick"
    os.makedirs(blocker)
    r = wisp("farm", "slurm", "bake", SCENE, "--res", RES, "--frames", "1-4", "--bricks", 2, "--cpus", 1,
             "-o", out / "cloud_####.vdb", "--dir", jobs, env=slurm.env)
    ids = job_ids(r.stdout)
    marker = str(jobs / "bricks" / "frame_0001_b1of2.wbrick")
    deadline, killed = time.time() + 60, []
    while time.time() < deadline and not killed:
        for pid in wisp_processes(marker):
            try:
                if open("/proc/%d/cmdline" % pid, "rb").read().split(b"\0")[1] == b"bake":
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)
            except (OSError, IndexError):
                pass
        time.sleep(0.02)
    assert killed, "frame 1 brick 1's wisp bake was never seen running"
    states = wait_job_done(slurm, ids["bake"], 8)
    assert states[1][0] == "FAILED" and states[6] == ("FAILED", "1:0"), states
    assert all(states[i] == ("COMPLETED", "0:0") for i in (2, 3, 4, 5, 7, 8)), states
    st = wisp("farm", "slurm", "status", jobs, env=slurm.env).stdout
    assert re.search(r"^frame 1 brick 1/2: failed \(FAILED, exit \S+, job %s_1\)" % ids["bake"], st, re.M), st
    assert re.search(r"^frame 3 brick 2/2: failed \(FAILED, exit 1:0, job %s_6\)" % ids["bake"], st, re.M), st
    assert "frames: 0 done, 0 running, 2 pending, 2 failed, 0 missing (of 4)" in st, st

    os.rmdir(blocker)
    done_bricks = {p: os.stat(jobs / "bricks" / p).st_mtime_ns for p in os.listdir(jobs / "bricks")
                   if p.endswith(".wbrick")}
    assert len(done_bricks) == 6
    r = wisp("farm", "slurm", "resubmit", jobs, env=slurm.env)
    again = job_ids(r.stdout)
    assert "bake job %s: 2 tasks (1,6)" % again["bake"] in r.stdout, r.stdout
    assert slurm.wait_idle(120), slurm.jobs_active()
    assert sorted(slurm.job_states(again["bake"])) == [1, 6]
    for f in range(1, 5):
        assert frame_bytes(out, f) == frame_bytes(reference, f), "frame %d" % f
    assert temporaries(out, jobs) == []
    st = wisp("farm", "slurm", "status", jobs, env=slurm.env).stdout
    assert "frames: 4 done, 0 running, 0 pending, 0 failed, 0 missing (of 4)" in st, st


def test_cancel_leaves_no_partial_file_and_no_process(slurm, tmp_path):
    out, jobs = tmp_path / "out", tmp_path / "jobs"
    r = wisp("farm", "slurm", "bake", SCENE, "--res", RES, "--frames", "1-6", "--bricks", 2, "--cpus", 1,
             "-o", out / "cloud_####.vdb", "--dir", jobs, env=slurm.env)
    ids = job_ids(r.stdout)
    deadline, seen = time.time() + 60, []
    while time.time() < deadline and not seen:
        seen = wisp_processes(str(jobs))
        time.sleep(0.05)
    assert seen, "no task of the bake was seen running"
    c = wisp("farm", "slurm", "cancel", jobs, env=slurm.env)
    assert "cancelled bake job %s" % ids["bake"] in c.stdout, c.stdout
    assert slurm.wait_idle(60), slurm.jobs_active()
    deadline = time.time() + 20
    while time.time() < deadline and wisp_processes(str(jobs)):
        time.sleep(0.1)
    assert wisp_processes(str(jobs)) == [], "processes left behind"
    states = slurm.job_states(ids["bake"])
    assert any(s == "CANCELLED" for s, _ in states.values()), states
    assert temporaries(out, jobs) == []
    # Whatever finished before the cancel is whole; nothing else is there.
    for p in os.listdir(jobs / "bricks"):
        assert os.path.getsize(jobs / "bricks" / p) == BRICK_BYTES, p
    assert not out.exists() or os.listdir(out) == []


def test_sbatch_failing_passes_its_message_on(slurm, tmp_path):
    r = wisp("farm", "slurm", "bake", SCENE, "--res", "16", "--frames", "1-2", "--partition", "nosuchpart",
             "-o", tmp_path / "out" / "c_####.vdb", "--dir", tmp_path / "jobs", env=slurm.env, check=False)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "sbatch" in r.stderr and "partition" in r.stderr.lower(), r.stderr
    assert not (tmp_path / "out").exists()


SIZE = ["--width", "160", "--height", "90"]


def test_render_split_by_frame_and_by_tile_is_byte_identical(slurm, tmp_path):
    ref = tmp_path / "ref"
    ref.mkdir()
    wisp("render", SCENE, *SIZE, "--frames", "1-6", "-o", ref / "frame_####.png", "--quiet")
    # Six frames, one task each (no merge job).
    out, jobs = tmp_path / "frames", tmp_path / "jobs_frames"
    r = wisp("farm", "slurm", "render", SCENE, *SIZE, "--frames", "1-6", "--cpus", 1,
             "-o", out / "frame_####.png", "--dir", jobs, env=slurm.env)
    ids = job_ids(r.stdout)
    assert "bake" in ids and "merge" not in ids, r.stdout
    # One frame in four tiles, joined by the merge job.
    out4, jobs4 = tmp_path / "tiles", tmp_path / "jobs_tiles"
    r = wisp("farm", "slurm", "render", SCENE, *SIZE, "--frames", "4-4", "--tiles", 4, "--cpus", 1,
             "-o", out4 / "frame_####.png", "--dir", jobs4, env=slurm.env)
    ids4 = job_ids(r.stdout)
    assert "4 tasks" in r.stdout and "merge" in ids4, r.stdout
    assert slurm.wait_idle(300), slurm.jobs_active()
    assert all(s == ("COMPLETED", "0:0") for s in slurm.job_states(ids["bake"]).values())
    assert sorted(slurm.job_states(ids4["bake"])) == [1, 2, 3, 4]
    frames = [open(ref / ("frame_%04d.png" % f), "rb").read() for f in range(1, 7)]
    assert len(set(frames)) == 6  # the cloud drifts: six different pictures
    for f in range(1, 7):
        assert open(out / ("frame_%04d.png" % f), "rb").read() == frames[f - 1], "frame %d" % f
    assert open(out4 / "frame_0004.png", "rb").read() == frames[3]
    assert os.listdir(jobs4 / "bricks") == [] and temporaries(out, out4, jobs, jobs4) == []


BLENDER = shutil.which("blender")


@pytest.mark.skipif(BLENDER is None, reason="Debian's blender is not installed (scripts/dev.sh installs it)")
def test_blender_bake_on_cluster_loads_the_sequence(slurm, tmp_path):
    env = dict(slurm.env, WISP_CLI=WISP, WISP_SOURCE_DIR=SOURCE_DIR, WISP_TEST_TMP=str(tmp_path / "blender"),
               BLENDER_USER_RESOURCES=str(tmp_path / "user"), OMP_NUM_THREADS="2")
    env["WISP_LIBRARY"] = os.environ.get("WISP_LIBRARY", "")
    if BLENDER.startswith("/usr/bin/"):
        env["PYTHONHOME"] = "/usr"  # Debian's Blender: its Python home (tests/blender/CMakeLists.txt)
    r = subprocess.run([BLENDER, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
                        os.path.join(os.path.dirname(os.path.abspath(__file__)), "blender_cluster.py")],
                       capture_output=True, text=True, env=env, timeout=400)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "checks passed" in r.stdout, r.stdout[-2000:]
