"""The sweep on a one-node Slurm cluster started here, through the Slurm profile; its result
files must equal a local run's.

The test installs Debian's slurm-wlm and munge if missing (as root; CI runs as root),
writes a slurm.conf into a temporary folder (no accounting; proctrack/linuxproc and
task/none, which work in containers without cgroups), starts munged (as the munge user,
unless one already answers), slurmctld and slurmd, and at the end stops exactly the daemons
it started, by the pids in their pid files."""
import csv
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(__file__))
from sweep_support import (SWEEP, TempDir, read_bytes, result_files, run_sweep,  # noqa: E402
                           small_config, write_config)


def sh(cmd, **kw):
    return subprocess.run(cmd, shell=isinstance(cmd, str), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, **kw)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def munge_works():
    return sh("munge -n 2>/dev/null | unmunge >/dev/null 2>&1").returncode == 0


def read_pid(path, timeout=20):
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            with open(path) as f:
                pid = int(f.read().strip())
            return pid
        except (OSError, ValueError):
            time.sleep(0.1)
    return None


def run_job_pids(out):
    """The pids of the sweep's run job processes (ebcs_sweep.run_job) working in `out`."""
    pids = []
    for proc in os.listdir("/proc"):
        if not proc.isdigit():
            continue
        try:
            with open(f"/proc/{proc}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ")
            if b"ebcs_sweep.run_job" in cmd and os.readlink(f"/proc/{proc}/cwd") == out:
                pids.append(int(proc))
        except OSError:
            continue
    return pids


def wait_term_handler(out, job, timeout=120):
    """Wait until the run job of Slurm job `job` of the sweep in `out` catches SIGTERM (its
    guard is installed, so a cancel is recorded as one): bit 15 of SigCgt in /proc/PID/status.
    Under load the job's Python can still be starting when squeue already says RUNNING."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        for pid in run_job_pids(out):
            try:
                with open(f"/proc/{pid}/environ", "rb") as f:
                    if f"SLURM_JOB_ID={job}".encode() not in f.read().split(b"\0"):
                        continue
                with open(f"/proc/{pid}/status") as f:
                    caught = next(int(ln.split()[1], 16) for ln in f if ln.startswith("SigCgt:"))
            except (OSError, StopIteration):
                continue
            if caught & (1 << (signal.SIGTERM - 1)):
                return True
        time.sleep(0.2)
    return False


def stop_pid(pid):
    if pid is None:
        return
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    for _ in range(100):
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


class Slurm(unittest.TestCase):
    started = []  # pids of the daemons this test started

    @classmethod
    def setUpClass(cls):
        if os.geteuid() != 0:
            raise unittest.SkipTest("needs root (apt-get and the Slurm daemons); CI runs as root")
        if not (shutil.which("slurmctld") and shutil.which("slurmd") and shutil.which("munged")):
            env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
            sh("apt-get update -qq", env=env)
            r = sh("apt-get install -y -qq slurm-wlm munge", env=env)
            if r.returncode != 0:
                raise AssertionError("cannot install slurm-wlm and munge:\n" + r.stdout[-3000:])
        cls.tmp = TempDir()
        cls.dir = cls.tmp.__enter__()
        os.chmod(cls.dir, 0o755)
        try:
            cls.start_cluster()
        except BaseException:
            cls.stop_cluster()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.stop_cluster()

    @classmethod
    def stop_cluster(cls):
        for pid in reversed(cls.started):
            stop_pid(pid)
        cls.started = []
        if getattr(cls, "tmp", None):
            cls.tmp.__exit__(None, None, None)

    @classmethod
    def start_cluster(cls):
        d = cls.dir
        if not munge_works():
            if not os.path.exists("/etc/munge/munge.key"):
                os.makedirs("/etc/munge", exist_ok=True)
                with open("/etc/munge/munge.key", "wb") as f:
                    f.write(os.urandom(1024))
                shutil.chown("/etc/munge/munge.key", "munge", "munge")
                os.chmod("/etc/munge/munge.key", 0o400)
            os.makedirs("/run/munge", exist_ok=True)
            shutil.chown("/run/munge", "munge", "munge")
            mdir = os.path.join(d, "munge")
            os.makedirs(mdir)
            shutil.chown(mdir, "munge", "munge")
            os.chmod(mdir, 0o700)
            pid_file = os.path.join(mdir, "munged.pid")
            r = sh(["su", "-s", "/bin/sh", "munge", "-c",
                    f"/usr/sbin/munged --pid-file={pid_file} --log-file={mdir}/munged.log"])
            if r.returncode != 0:
                raise AssertionError("munged did not start:\n" + r.stdout)
            cls.started.append(read_pid(pid_file))
            for _ in range(50):
                if munge_works():
                    break
                time.sleep(0.1)
            if not munge_works():
                raise AssertionError("munge -n | unmunge fails after starting munged")
        for sub in ("state", "spool", "logs"):
            os.makedirs(os.path.join(d, sub))
        cpus = os.cpu_count() or 1
        with open("/proc/meminfo") as f:
            mem_kb = int(next(line for line in f if line.startswith("MemTotal:")).split()[1])
        node = socket.gethostname().split(".")[0]
        conf = os.path.join(d, "slurm.conf")
        with open(conf, "w") as f:
            f.write(f"""ClusterName=ebcstest
SlurmctldHost={node}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
MinJobAge=600
KillWait=2
SlurmdTimeout=10
MessageTimeout=5
AuthInfo=cred_expire=10
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/logs/slurmctld.log
SlurmdLogFile={d}/logs/slurmd.log
SchedulerParameters=defer_batch,bf_interval=5
NodeName={node} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={int(mem_kb / 1024 * 0.9)} State=UNKNOWN
PartitionName=test Nodes={node} Default=YES MaxTime=INFINITE State=UP
""")
        cls.env = dict(os.environ, SLURM_CONF=conf)
        for daemon, pid_file in (("slurmctld", "slurmctld.pid"), ("slurmd", "slurmd.pid")):
            r = sh([daemon, "-f", conf], env=cls.env)
            if r.returncode != 0:
                raise AssertionError(f"{daemon} did not start:\n{r.stdout}")
            pid = read_pid(os.path.join(d, pid_file))
            if pid is None:
                log = open(os.path.join(d, "logs", daemon + ".log")).read()[-3000:]
                raise AssertionError(f"{daemon} wrote no pid file; its log:\n{log}")
            cls.started.append(pid)
        deadline = time.time() + 60
        while time.time() < deadline:
            st = sh(["sinfo", "-h", "-o", "%T"], env=cls.env).stdout.strip()
            if st in ("idle", "mixed", "allocated"):
                break
            time.sleep(0.5)
        else:
            raise AssertionError(f"the node is not idle after 60 s (sinfo: {st!r})")

    def test_sweep_through_the_slurm_profile_equals_a_local_run(self):
        # Two (part, gripper) runs with all their stages per Slurm job.
        # cells_per_job 4: two runs of two cells each per submitted job.
        cfg = write_config(self.dir, small_config(cells_per_job=4))
        local = os.path.join(self.dir, "local")
        r = run_sweep(cfg, local, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        slurm = os.path.join(self.dir, "slurm")
        r = run_sweep(cfg, slurm, "--profile", "slurm", "--jobs", "4", env=self.env, timeout=900)
        self.__class__.local = local
        logs = os.path.join(slurm, "logs", "slurm")
        if r.returncode != 0:
            tails = ""
            for f in sorted(os.listdir(logs))[:2] if os.path.isdir(logs) else []:
                with open(os.path.join(logs, f)) as log:
                    tails += f"\n--- {f}\n" + log.read()[-2000:]
            self.fail(f"the Slurm sweep failed (exit {r.returncode}):\n{r.stdout[-4000:]}{tails}")
        # The jobs really went through Slurm, grouped: 4 runs in 2 jobs, one log each.
        self.assertTrue(os.path.isdir(logs), "no Slurm job logs")
        self.assertEqual(len(os.listdir(logs)), 2, sorted(os.listdir(logs)))
        files = result_files(local)
        self.assertEqual(result_files(slurm), files)
        for f in files:
            self.assertEqual(read_bytes(os.path.join(slurm, f)), read_bytes(os.path.join(local, f)), f)


    # --- faults: a job cancelled, a job past its time limit, slurmd lost and back ---------
    # Each sweep has one run per submitted job (cells_per_job 2: the two sets of a run), the
    # jobs made slow by a test hook (EBCS_SWEEP_TEST_SLEEP, ebcs_sweep/run_job.py) so that the
    # fault lands mid-run. After a plain rerun the result files equal a local run's.

    def reference(self):
        if getattr(self.__class__, "ref", None) is None:
            ref = os.path.join(self.dir, "ref")
            r = run_sweep(write_config(self.dir, small_config(), "ref.yaml"), ref, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stdout[-4000:])
            self.__class__.ref = ref
        return self.ref

    def running_jobs(self):
        out = sh(["squeue", "-h", "-o", "%i %T"], env=self.env).stdout.split("\n")
        return [ln.split()[0] for ln in out if ln.strip().endswith("RUNNING")]

    def start_sweep(self, name, sleep, **cfg):
        config = write_config(self.dir, small_config(cells_per_job=2, **cfg), f"{name}.yaml")
        out = os.path.join(self.dir, name)
        env = dict(self.env, EBCS_SWEEP_TEST_SLEEP=sleep)
        p = subprocess.Popen([SWEEP, config, "--out", out, "--profile", "slurm", "--jobs", "4",
                              "--progress-interval", "5"], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, env=env)
        return config, out, p

    def wait_running(self, p, timeout=120):
        deadline = time.time() + timeout
        while time.time() < deadline and p.poll() is None:
            jobs = self.running_jobs()
            if jobs:
                return jobs
            time.sleep(0.5)
        self.fail("no Slurm job started running")

    def finish_and_rerun(self, config, out, p, expect, timeout=600):
        try:
            first, _ = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            self.fail("the sweep did not end after the fault")
        with open(os.path.join(out, "failures.csv")) as f:
            failed = list(csv.DictReader(f))
        if expect is not None:
            self.assertEqual(p.returncode, 1, first[-3000:])
            self.assertTrue(failed, first[-3000:])
            self.assertTrue(any(expect in row["status"] for row in failed),
                            [row["status"] for row in failed])
            self.assertIn("cells done", first)
        r = run_sweep(config, out, "--profile", "slurm", "--jobs", "4", env=self.env,
                      timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-4000:])
        ref = self.reference()
        files = result_files(ref)
        self.assertEqual(result_files(out), files)
        for f in files:
            self.assertEqual(read_bytes(os.path.join(out, f)), read_bytes(os.path.join(ref, f)), f)

    def test_fault_a_job_cancelled_mid_run(self):
        config, out, p = self.start_sweep("cancelled", "parallel_jaw_fig5:25")
        job = self.wait_running(p)[0]
        # Mid-run: once its guard catches SIGTERM (a fixed sleep was not enough on a loaded
        # machine: the job was cancelled before, and left no record to say so).
        self.assertTrue(wait_term_handler(out, job), f"job {job}'s run job never caught SIGTERM")
        time.sleep(1)
        sh(["scancel", job], env=self.env)
        self.finish_and_rerun(config, out, p, "cancel")

    def test_fault_a_job_past_its_time_limit(self):
        # One minute per job; the obj1 runs sleep past it, the others do not.
        config, out, p = self.start_sweep("timeout", "obj1/:150", time_limit_min=1)
        self.finish_and_rerun(config, out, p, "time limit")

    def test_fault_slurmd_killed_and_restarted(self):
        # A node lost and back: slurmd and the running jobs' processes killed (SIGKILL),
        # slurmd started again 5 s later. Slurm finds the jobs missing and requeues them
        # (JobRequeue's default); whatever it does, a rerun completes the sweep.
        config, out, p = self.start_sweep("slurmd", "s6000:20")
        self.wait_running(p)
        pid = read_pid(os.path.join(self.dir, "slurmd.pid"))
        os.kill(pid, signal.SIGKILL)
        for pid in run_job_pids(out):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(5)
        r = sh(["slurmd", "-f", os.path.join(self.dir, "slurm.conf")], env=self.env)
        self.assertEqual(r.returncode, 0, r.stdout)
        new = None
        for _ in range(100):
            new = read_pid(os.path.join(self.dir, "slurmd.pid"))
            if new and new != pid:
                break
            time.sleep(0.1)
        self.__class__.started = [x for x in self.started if x != pid] + [new]
        # Whatever the outage did to the running jobs, a rerun completes the sweep.
        self.finish_and_rerun(config, out, p, None)


if __name__ == "__main__":
    unittest.main(verbosity=2)
