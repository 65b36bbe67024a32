"""A throw-away single-node SLURM cluster on this machine, for tests/workflow/test_slurm.py.

Debian's own packages (slurmctld, slurmd, slurm-client, munge; installed with apt-get when
missing), one node called `localhost` with this machine's CPUs and a pretend GPU, two
partitions (`debug`, the default, and `gpu`), munge authentication, and no cgroups, no
accounting database: jobs are recorded by `jobcomp/filetxt` and stay in `squeue
--states=all` for `MinJobAge` seconds. Everything it writes lives in one directory, except
the two files SLURM only reads from /etc/slurm (the SLURM executor plugin's job step drops
`SLURM_CONF`, so the config must sit at its compiled-in path); both are removed again on
stop.

It refuses (ClusterUnavailable, with the reason) rather than touch a machine that has a
SLURM or munge of its own: a running slurmctld/slurmd/slurmstepd/munged, an
/etc/slurm/slurm.conf it did not write, or SLURM's ports in use. Every process it starts
is its own child, so `stop()` ends them by pid; it is safe to call at any point, twice.
"""

from __future__ import annotations

import atexit
import os
import re
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

PACKAGES = ("slurmctld", "slurmd", "slurm-client", "munge")
COMMANDS = ("slurmctld", "slurmd", "sbatch", "squeue", "scancel", "scontrol", "sinfo",
            "munged", "munge", "unmunge")
SLURM_CONF = Path("/etc/slurm/slurm.conf")
GRES_CONF = Path("/etc/slurm/gres.conf")
MARKER = "# Written by brash-turn's tests/helpers/slurm_cluster.py: a throw-away test cluster."
CLUSTER_NAME = "brashturntest"
PORTS = (6817, 6818)                      # slurmctld, slurmd (SLURM's defaults)
# What must not be running after the tests (and must not be running before them either:
# a machine with its own SLURM or munge is not ours to reconfigure).
DAEMON_PATTERN = "slurmctld|slurmd|slurmstepd|munged"
MIN_JOB_AGE_S = 3600                      # finished jobs stay listed by squeue this long


class ClusterUnavailable(RuntimeError):
    """The cluster cannot be started here; the message says why."""


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("true", "1", "yes")


def _run(cmd, timeout=30, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)


def _ancestors() -> set[int]:
    """This process and its parents (a pytest command line may itself contain 'slurm')."""
    pids, pid = set(), os.getpid()
    while pid > 1:
        pids.add(pid)
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
            pid = int(stat.rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            break
    return pids


def running_daemons(pattern: str = DAEMON_PATTERN) -> list[str]:
    """'pid command' of every process whose command line matches `pattern`, as
    `pgrep -a -f` lists them (zombies included), this process and its parents excepted."""
    own = _ancestors()
    if shutil.which("pgrep"):
        out = _run(["pgrep", "-a", "-f", pattern]).stdout
        found = [line for line in out.splitlines() if line.strip()]
    else:
        found, rx = [], re.compile(pattern)
        for proc in Path("/proc").iterdir():
            if not proc.name.isdigit():
                continue
            try:
                cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode().strip()
                cmd = cmd or (proc / "comm").read_text().strip()
            except OSError:
                continue
            if rx.search(cmd):
                found.append(f"{proc.name} {cmd}")
    return [line for line in found if int(line.split()[0]) not in own]


def ensure_packages() -> None:
    """Install the Debian packages when a command is missing (root, apt-get). Services
    are kept from starting during the install (policy-rc.d), so the machine gets no
    daemon it did not ask the tests for."""
    if all(shutil.which(c) for c in COMMANDS):
        return
    if not shutil.which("apt-get"):
        raise ClusterUnavailable(f"{', '.join(c for c in COMMANDS if not shutil.which(c))} "
                                 "not installed and no apt-get to install them")
    policy = Path("/usr/sbin/policy-rc.d")
    made_policy = not policy.exists()
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    install = ["apt-get", "install", "-y", "-q", "--no-install-recommends", *PACKAGES]
    try:
        if made_policy:
            policy.write_text("#!/bin/sh\n# brash-turn tests: start no service\nexit 101\n")
            policy.chmod(0o755)
        proc = _run(install, timeout=600, env=env)
        if proc.returncode != 0:                      # a fresh machine: no package lists
            _run(["apt-get", "update", "-q"], timeout=600, env=env)
            proc = _run(install, timeout=600, env=env)
    except subprocess.TimeoutExpired as err:
        raise ClusterUnavailable(f"{' '.join(err.cmd)} timed out") from None
    finally:
        if made_policy:
            policy.unlink(missing_ok=True)
    if proc.returncode != 0:
        raise ClusterUnavailable(f"`{' '.join(install)}` failed: {proc.stderr.strip()[-800:]}")
    missing = [c for c in COMMANDS if not shutil.which(c)]
    if missing:
        raise ClusterUnavailable(f"installed {', '.join(PACKAGES)} but still no {missing}")


def _port_in_use(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("0.0.0.0", port))
        except OSError:
            return True
    return False


def _memory_mb() -> int:
    for line in Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    return 0


def parse_records(text: str) -> list[dict[str, str]]:
    """jobcomp/filetxt lines ('JobId=3 UserId=root(0) ... JobState=COMPLETED ...')."""
    return [dict(re.findall(r"(\w+)=(\S*)", line)) for line in text.splitlines() if line]


class SlurmCluster:
    def __init__(self, directory: Path):
        self.dir = Path(directory).resolve()
        self.cpus = len(os.sched_getaffinity(0))
        self.jobcomp_log = self.dir / "jobcomp.log"
        self._procs: dict[str, subprocess.Popen] = {}
        self._wrote: list[Path] = []
        self._old_sigterm = None
        self.started = self.stopped = False

    # -- start --------------------------------------------------------------------------

    def preflight(self) -> None:
        if os.geteuid() != 0:
            raise ClusterUnavailable("needs root: it installs Debian packages, writes "
                                     f"{SLURM_CONF} and runs the SLURM and munge daemons")
        if not Path("/etc/debian_version").exists():
            raise ClusterUnavailable("not a Debian machine (the cluster is made from "
                                     "Debian's slurm-wlm and munge packages)")
        ensure_packages()
        if running := running_daemons():
            raise ClusterUnavailable("SLURM or munge is already running here, not ours to "
                                     "reconfigure or stop: " + "; ".join(running))
        for path in (SLURM_CONF, GRES_CONF):
            if path.exists() and MARKER not in path.read_text(errors="replace"):
                raise ClusterUnavailable(f"{path} exists and was not written by this "
                                         "test: this machine has a SLURM set-up of its own")
        if busy := [p for p in PORTS if _port_in_use(p)]:
            raise ClusterUnavailable(f"SLURM's ports {busy} are in use")

    def slurm_conf(self) -> str:
        d = self.dir
        memory = max(_memory_mb(), 8000)   # >= any job's --mem; not enforced (no cgroups)
        return f"""{MARKER}
# State, logs and job records: {d}
ClusterName={CLUSTER_NAME}
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
MailProg=/bin/true
# No cgroups, no accounting database.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc={self.jobcomp_log}
# squeue is the status command: finished jobs must stay listed for more than 3 times
# --slurm-init-seconds-before-status-checks, and for the tests' checks after a run.
MinJobAge={MIN_JOB_AGE_S}
KillWait=5
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# A pretend GPU (gres.conf: File=/dev/null), for the profile's GPU setting.
GresTypes=gpu
NodeName=localhost NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={memory} Gres=gpu:1 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
PartitionName=gpu Nodes=localhost Default=NO MaxTime=INFINITE State=UP
"""

    def _write(self, path: Path, text: str) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        self._wrote.append(path)

    def _daemon(self, name: str, cmd: list[str], **kw) -> None:
        env = {"PATH": "/usr/sbin:/usr/bin:/sbin:/bin", "LANG": "C.UTF-8"}
        with open(self.dir / f"{name}.out", "w") as out:
            # Own session: a Ctrl-C in the terminal reaches pytest (which then tears the
            # cluster down in order), not the daemons.
            self._procs[name] = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT,
                                                 stdin=subprocess.DEVNULL, env=env,
                                                 cwd=self.dir, start_new_session=True, **kw)

    def _wait_for(self, what: str, ready, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for name, proc in self._procs.items():
                if proc.poll() is not None:
                    raise ClusterUnavailable(f"{name} exited ({proc.returncode}) while "
                                             f"waiting for {what}\n{self.log_tails()}")
            try:
                if ready():
                    return
            except (OSError, subprocess.SubprocessError):
                pass                                  # e.g. a client timing out: not yet
            time.sleep(0.5)
        raise ClusterUnavailable(f"timed out after {timeout:.0f} s waiting for {what}\n"
                                 f"{self.log_tails()}")

    def start(self) -> None:
        self.preflight()
        self.started = True
        atexit.register(self.stop)     # should the fixture's teardown never run
        for sub in ("state", "spool"):
            (self.dir / sub).mkdir(parents=True, exist_ok=True)
        self._write(SLURM_CONF, self.slurm_conf())
        self._write(GRES_CONF, f"{MARKER}\nNodeName=localhost Name=gpu File=/dev/null\n")
        self._catch_sigterm()

        # munge: the package's key and socket directory, run as the munge user.
        if not Path("/etc/munge/munge.key").exists():
            _run(["mungekey", "--create"], user="munge", group="munge")
        sock_dir = Path("/run/munge")
        sock_dir.mkdir(mode=0o755, exist_ok=True)
        shutil.chown(sock_dir, "munge", "munge")
        self._daemon("munged", ["munged", "--foreground"], user="munge", group="munge",
                     extra_groups=[])

        def munge_works():
            cred = _run(["munge", "-n"])
            return cred.returncode == 0 and _run(["unmunge"], input=cred.stdout).returncode == 0
        self._wait_for("munged", munge_works, 20)

        self._daemon("slurmctld", ["slurmctld", "-D"])
        self._wait_for("slurmctld", lambda: "UP" in _run(["scontrol", "ping"]).stdout, 30)
        self._daemon("slurmd", ["slurmd", "-D", "-N", "localhost"])
        self._wait_for("node localhost to be idle",
                       lambda: _run(["sinfo", "-h", "-n", "localhost", "-o", "%t"])
                       .stdout.split()[:1] == ["idle"], 60)

    # -- inspection ---------------------------------------------------------------------

    def records(self) -> list[dict[str, str]]:
        """SLURM's own record of every finished job (jobcomp/filetxt)."""
        if not self.jobcomp_log.exists():
            return []
        return parse_records(self.jobcomp_log.read_text())

    def queue(self) -> list[dict[str, str]]:
        """`squeue --states=all`: jobs queued, running, or finished less than MinJobAge
        ago, with what they were given."""
        fields = {"id": "%i", "state": "%T", "name": "%j", "comment": "%k", "partition": "%P",
                  "time_limit": "%l", "memory": "%m", "cpus": "%C", "nodes": "%N",
                  "gres": "%b"}
        out = _run(["squeue", "--states=all", "-h", "-o", "|".join(fields.values())]).stdout
        return [dict(zip(fields, line.split("|"))) for line in out.splitlines() if line]

    def log_tails(self, n: int = 15) -> str:
        parts = []
        for path in sorted(self.dir.glob("*.out")) + sorted(self.dir.glob("*.log")):
            if path == self.jobcomp_log:
                continue
            lines = path.read_text(errors="replace").splitlines()[-n:]
            parts.append(f"--- {path.name}\n" + "\n".join(lines))
        return "\n".join(parts)

    # -- stop ---------------------------------------------------------------------------

    def _alive(self, name: str) -> bool:
        return name in self._procs and self._procs[name].poll() is None

    def _end(self, name: str, timeout: float) -> None:
        proc = self._procs.get(name)
        if proc is None:
            return
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)

    def _job_processes(self) -> list[int]:
        """slurmstepd and job processes left behind: slurmstepd detaches from slurmd, so
        they are found by name (none ran before the start) or by this cluster's name in
        their environment."""
        pids = []
        tag = f"SLURM_CLUSTER_NAME={CLUSTER_NAME}".encode()
        own = _ancestors()
        for proc in Path("/proc").iterdir():
            if not proc.name.isdigit() or int(proc.name) in own:
                continue
            try:
                if ((proc / "comm").read_text().strip() == "slurmstepd"
                        or tag in (proc / "environ").read_bytes().split(b"\0")):
                    pids.append(int(proc.name))
            except OSError:
                continue
        return pids

    def stop(self) -> None:
        """Cancel every job, shut SLURM down, stop munged, remove the config files."""
        if self.stopped:
            return
        if self._alive("slurmctld"):
            try:
                ids = _run(["squeue", "-h", "-o", "%i"]).stdout.split()
                if ids:
                    _run(["scancel", *ids])
                    deadline = time.monotonic() + 30
                    while time.monotonic() < deadline and _run(
                            ["squeue", "-h", "-t", "PD,R,CG,CF,S", "-o", "%i"]).stdout.strip():
                        time.sleep(0.5)
                _run(["scontrol", "shutdown"])
            except (OSError, subprocess.SubprocessError):
                pass
        self._end("slurmctld", 20)
        if self._alive("slurmd"):                # without a controller to tell it to go
            self._procs["slurmd"].terminate()
        self._end("slurmd", 20)
        for _ in range(3 if self.started else 0):   # never another set-up's processes
            pids = self._job_processes()
            if not pids:
                break
            for pid in pids:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            time.sleep(0.5)
        if self._alive("munged"):
            self._procs["munged"].terminate()    # what `munged --stop` does
        self._end("munged", 10)
        for path in self._wrote:
            try:
                if MARKER in path.read_text():
                    path.unlink()
            except OSError:
                pass
        self._wrote.clear()
        self._restore_sigterm()
        if self.started:
            self.stopped = True
            atexit.unregister(self.stop)

    # A SIGTERM to pytest (a CI runner giving up) becomes a KeyboardInterrupt, so the
    # fixture's teardown still stops the daemons.
    def _catch_sigterm(self) -> None:
        if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
            def interrupt(signum, frame):
                raise KeyboardInterrupt("SIGTERM")
            self._old_sigterm = signal.signal(signal.SIGTERM, interrupt)

    def _restore_sigterm(self) -> None:
        if self._old_sigterm is not None:
            signal.signal(signal.SIGTERM, self._old_sigterm)
            self._old_sigterm = None
