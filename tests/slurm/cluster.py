"""A private single-node Slurm cluster in a temporary folder (munged,
slurmctld, slurmd), for the Slurm tier and its benchmark.

Follows the design notes' single-node set-up (SLURM.md): every state,
spool, pid and log file in the folder, free ports, the daemons as the
user who starts them, no cgroups and no accounting daemon, finished jobs
kept visible to scontrol for an hour.  stop() cancels every job, waits for
the job processes to go, then stops the daemons by the PIDs in their pid
files (never by name), whatever happened before.
"""
import os
import shutil
import signal
import socket
import subprocess
import time

PACKAGES = ["slurmctld", "slurmd", "slurm-client", "munge"]
PROGRAMS = ["munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel"]
SBIN = ["/usr/sbin", "/usr/bin", "/sbin", "/bin"]


def find(prog):
    for d in SBIN:
        p = os.path.join(d, prog)
        if os.access(p, os.X_OK):
            return p
    return shutil.which(prog)


def missing_programs():
    return [p for p in PROGRAMS if not find(p)]


def ensure_installed():
    """Installs the Debian packages through the project's set-up when a
    program is missing.  Returns None when every program is there, else the
    reason Slurm cannot be installed here."""
    if not missing_programs():
        return None
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    if os.geteuid() == 0 and shutil.which("apt-get"):
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        r = subprocess.run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", *PACKAGES],
                           capture_output=True, text=True, env=env)
        if r.returncode != 0:
            subprocess.run(["apt-get", "update", "-qq"], capture_output=True, env=env)
            r = subprocess.run(["apt-get", "install", "-y", "-qq", "--no-install-recommends", *PACKAGES],
                               capture_output=True, text=True, env=env)
        if r.returncode == 0 and not missing_programs():
            return None
        return "apt-get install %s failed: %s" % (" ".join(PACKAGES), r.stderr.strip()[-400:])
    return ("Slurm's programs %s are missing and cannot be installed here (not root, or no apt-get); "
            "scripts/dev.sh installs them: %s" % (", ".join(missing_programs()), root))


def free_ports(n):
    socks, ports = [], []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
        ports.append(s.getsockname()[1])
    for s in socks:
        s.close()
    return ports


def real_memory():
    out = subprocess.run([find("slurmd"), "-C"], capture_output=True, text=True).stdout
    for tok in out.split():
        if tok.startswith("RealMemory="):
            return max(1, int(tok.split("=")[1]) - 256)
    return 1024


class Cluster:
    def __init__(self, folder, cpus=None):
        self.dir = os.path.abspath(folder)
        self.cpus = cpus or os.cpu_count() or 1
        self.pidfiles = []
        os.makedirs(self.dir, exist_ok=True)
        self.env = dict(os.environ)
        self.env["SLURM_CONF"] = os.path.join(self.dir, "slurm.conf")

    # -- set-up ----------------------------------------------------------
    def _write_conf(self):
        d = self.dir
        user = subprocess.run(["id", "-un"], capture_output=True, text=True).stdout.strip()
        ctl, node = free_ports(2)
        self.sock = os.path.join(d, "munge", "munge.socket.2")
        lines = [
            "ClusterName=wisptest",
            "SlurmctldHost=localhost(127.0.0.1)",
            "SlurmUser=%s" % user, "SlurmdUser=%s" % user,
            "SlurmctldPort=%d" % ctl, "SlurmdPort=%d" % node,
            "AuthType=auth/munge", "CredType=cred/munge", "AuthInfo=socket=%s" % self.sock,
            "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none", "MpiDefault=none",
            "JobAcctGatherType=jobacct_gather/none", "AccountingStorageType=accounting_storage/none",
            "MailProg=/bin/true",
            "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core", "SchedulerType=sched/backfill",
            "SchedulerParameters=batch_sched_delay=0,sched_min_interval=0",
            "ReturnToService=2", "MinJobAge=3600", "KillWait=5",
            "JobCompType=jobcomp/filetxt", "JobCompLoc=%s/jobcomp.txt" % d,
            "StateSaveLocation=%s/state" % d, "SlurmdSpoolDir=%s/spool" % d,
            "SlurmctldPidFile=%s/slurmctld.pid" % d, "SlurmdPidFile=%s/slurmd.pid" % d,
            "SlurmctldLogFile=%s/slurmctld.log" % d, "SlurmdLogFile=%s/slurmd.log" % d,
            "NodeName=localhost NodeAddr=127.0.0.1 CPUs=%d RealMemory=%d State=UNKNOWN"
            % (self.cpus, real_memory()),
            "PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP",
        ]
        for sub in ("state", "spool", "munge"):
            os.makedirs(os.path.join(d, sub), exist_ok=True)
        os.chmod(os.path.join(d, "munge"), 0o711)  # munged refuses a 0700 socket folder
        with open(self.env["SLURM_CONF"], "w") as f:
            f.write("\n".join(lines) + "\n")

    def start(self):
        self._write_conf()
        d = self.dir
        key = os.path.join(d, "munge", "munge.key")
        subprocess.run([find("mungekey"), "-c", "-b", "1024", "-k", key], check=True, capture_output=True)
        os.chmod(key, 0o600)
        mpid = os.path.join(d, "munge", "munged.pid")
        self.pidfiles.append(mpid)
        subprocess.run([find("munged"), "-S", self.sock, "--key-file=" + key, "--pid-file=" + mpid,
                        "--log-file=" + os.path.join(d, "munge", "munged.log"),
                        "--seed-file=" + os.path.join(d, "munge", "munged.seed"), "--force"],
                       check=True, capture_output=True)
        self.pidfiles.append(os.path.join(d, "slurmctld.pid"))
        subprocess.run([find("slurmctld"), "-f", self.env["SLURM_CONF"]], check=True, env=self.env,
                       capture_output=True)
        self.pidfiles.append(os.path.join(d, "slurmd.pid"))
        subprocess.run([find("slurmd"), "-f", self.env["SLURM_CONF"], "-N", "localhost"], check=True,
                       env=self.env, capture_output=True)
        deadline = time.time() + 30
        while time.time() < deadline:
            r = self.run("sinfo", "-h", "-o", "%T", check=False)
            if r.returncode == 0 and r.stdout.strip() in ("idle", "idle*") and "*" not in r.stdout:
                return self
            time.sleep(0.2)
        raise RuntimeError("the test node did not become idle in 30 s: %s\n%s" % (
            self.run("sinfo", check=False).stdout, self.log_tail()))

    # -- use -------------------------------------------------------------
    def run(self, prog, *args, check=True, timeout=60):
        r = subprocess.run([find(prog) or prog, *map(str, args)], capture_output=True, text=True,
                           env=self.env, timeout=timeout)
        if check and r.returncode != 0:
            raise RuntimeError("%s %s: %s" % (prog, " ".join(map(str, args)), r.stderr))
        return r

    def jobs_active(self):
        r = self.run("squeue", "-h", "-o", "%i %T", check=False)
        return [l for l in r.stdout.splitlines() if l.strip()]

    def wait_idle(self, timeout=240):
        """Waits until no job is pending or running; True when so."""
        deadline = time.time() + timeout
        while time.time() < deadline:
            if not self.jobs_active():
                return True
            time.sleep(0.3)
        return False

    def job_states(self, job):
        """{array task id: (state, exit code)} from scontrol's records."""
        r = self.run("scontrol", "-o", "show", "job", job, check=False)
        out = {}
        for line in r.stdout.splitlines():
            f = dict(t.split("=", 1) for t in line.split() if "=" in t)
            # A pending array's line covers a set of tasks: "3-8", "1,6", "2-9%4".
            for part in f.get("ArrayTaskId", "").split("%")[0].split(","):
                a, _, b = part.partition("-")
                if a.isdigit() and (not b or b.isdigit()):
                    for i in range(int(a), int(b or a) + 1):
                        out[i] = (f.get("JobState"), f.get("ExitCode"))
        return out

    def log_tail(self, n=40):
        out = []
        for name in ("slurmctld.log", "slurmd.log"):
            p = os.path.join(self.dir, name)
            if os.path.exists(p):
                out.append("== %s\n%s" % (name, "".join(open(p).readlines()[-n:])))
        return "\n".join(out)

    # -- teardown --------------------------------------------------------
    def stop(self):
        """Cancels every job, waits for them, then stops the daemons by the
        PIDs in their pid files (slurmd, slurmctld, munged)."""
        try:
            ids = [l.split()[0] for l in self.jobs_active()]
            if ids:
                self.run("scancel", *ids, check=False)
            self.wait_idle(timeout=30)
        except Exception:
            pass
        for pf in reversed(self.pidfiles):
            try:
                pid = int(open(pf).read().split()[0])
            except (OSError, ValueError, IndexError):
                continue
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                continue
            deadline = time.time() + 10
            while time.time() < deadline:
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass

    def __enter__(self):
        try:
            return self.start()
        except BaseException:
            self.stop()
            raise

    def __exit__(self, *exc):
        self.stop()
        return False
