"""A throwaway single-node SLURM for tests: munged, slurmctld and slurmd on this machine.

`single_node_cluster(base)` writes a slurm.conf (state, spool, logs and PID files under `base`, free
TCP ports), starts the daemons in the foreground as child processes and yields a `Cluster`. On exit it
cancels the cluster's jobs, stops only the daemons it started, by PID, and removes the slurm.conf. A
munged that already answers on the default socket is reused and left running.

The slurm.conf goes to SLURM's default path, /etc/slurm/slurm.conf: the SLURM executor's job step
runs `srun` inside each job with every SLURM_* variable but a few removed, SLURM_CONF included, so a
private path would not reach it. A machine that has a slurm.conf of its own is left alone (no cluster).

Needs root (slurmd starts job steps as the submitting user), Debian's `slurm-wlm` and `munge`
packages; `install_packages()` adds them with apt-get. The configuration is the smallest that runs
jobs without cgroups or an accounting database: `sacct` does not work on this cluster, so Snakemake's
SLURM executor must query job states with squeue (`--slurm-status-command squeue`), and `MinJobAge`
keeps finished jobs visible to squeue for an hour (the tests read every job's final state once the run and the
session's tiny local run beside it are done, which took more than SLURM's default 5 minutes on two busy cores).
"""

import os
import shutil
import socket
import subprocess
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

PACKAGES = ("slurm-wlm", "munge")
DAEMONS = ("/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/sbin/munged")
CLIENTS = ("sbatch", "squeue", "scancel", "sinfo", "srun", "munge", "unmunge")
MUNGE_SOCKET_DIR = Path("/run/munge")
SLURM_CONF = Path("/etc/slurm/slurm.conf")
MARK = "# written by tests/slurm_cluster.py (rft-wheels) for a test cluster; removed when it stops\n"


def _conf_is_ours() -> bool:
    try:
        return SLURM_CONF.read_text().startswith(MARK)
    except OSError:
        return False


def missing_commands() -> list:
    return [c for c in DAEMONS if not os.access(c, os.X_OK)] + [c for c in CLIENTS if shutil.which(c) is None]


def why_unavailable() -> str | None:
    """None if a cluster can be started here (installing the packages if need be), else the reason."""
    if os.geteuid() != 0:
        return "starting slurmctld/slurmd needs root"
    if missing_commands() and shutil.which("apt-get") is None:
        return f"SLURM is not installed ({', '.join(missing_commands())} missing) and there is no apt-get"
    if SLURM_CONF.exists() and not _conf_is_ours():
        return f"{SLURM_CONF} exists: this machine has a SLURM configuration of its own, left alone"
    return None


def install_packages() -> None:
    """apt-get install slurm-wlm munge (with an `apt-get update` if the package lists are stale)."""
    if not missing_commands():
        return
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    install = ["apt-get", "install", "-y", "-q", "--no-install-recommends", *PACKAGES]
    if subprocess.run(install, env=env, capture_output=True, text=True).returncode != 0:
        subprocess.run(["apt-get", "update", "-q"], env=env, check=True, capture_output=True, text=True)
        proc = subprocess.run(install, env=env, capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(install)} failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    if missing_commands():
        raise RuntimeError(f"still missing after apt-get install: {missing_commands()}")


@dataclass
class Cluster:
    base: Path
    conf: Path
    node: str
    cpus: int
    env: dict
    processes: dict = field(default_factory=dict)

    def run(self, *args, check=True) -> subprocess.CompletedProcess:
        return subprocess.run(args, env=self.env, capture_output=True, text=True, check=check, timeout=30)

    def logs(self) -> str:
        """The daemons' log tails, for assertion messages."""
        parts = []
        for name in ("slurmctld", "slurmd"):
            path = self.base / f"{name}.log"
            if path.exists():
                parts.append(f"--- {path}\n" + "\n".join(path.read_text(errors="replace").splitlines()[-30:]))
        return "\n".join(parts)


def _free_ports(n: int) -> list:
    sockets = [socket.socket() for _ in range(n)]
    try:
        for s in sockets:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in sockets]
    finally:
        for s in sockets:
            s.close()


def _munge_works() -> bool:
    try:
        cred = subprocess.run(["munge", "-n"], capture_output=True, timeout=10)
        if cred.returncode != 0:
            return False
        return subprocess.run(["unmunge"], input=cred.stdout, capture_output=True, timeout=10).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def _wait(condition, timeout: float, what: str, processes: dict, cluster: Cluster | None = None) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for name, proc in processes.items():
            if proc.poll() is not None:
                logs = cluster.logs() if cluster else ""
                raise RuntimeError(f"{name} exited with {proc.returncode} while waiting for {what}\n{logs}")
        if condition():
            return
        time.sleep(0.2)
    raise RuntimeError(f"timed out after {timeout} s waiting for {what}\n{cluster.logs() if cluster else ''}")


def _node_line() -> tuple:
    """`slurmd -C`'s NodeName line (this machine's CPUs, sockets, cores, memory), its node name and CPUs."""
    out = subprocess.run(["/usr/sbin/slurmd", "-C"], capture_output=True, text=True, check=True).stdout
    line = next(ln for ln in out.splitlines() if ln.startswith("NodeName="))
    fields = dict(word.split("=", 1) for word in line.split())
    return line, fields["NodeName"], int(fields["CPUs"])


def write_conf(base: Path) -> tuple:
    line, node, cpus = _node_line()
    ctld_port, slurmd_port = _free_ports(2)
    for sub in ("state", "spool"):
        (base / sub).mkdir(parents=True, exist_ok=True)
    conf = SLURM_CONF
    conf.parent.mkdir(parents=True, exist_ok=True)
    conf.write_text(
        MARK
        + f"""\
ClusterName=rfttest
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser=root
AuthType=auth/munge
StateSaveLocation={base}/state
SlurmdSpoolDir={base}/spool
SlurmctldPidFile={base}/slurmctld.pid
SlurmdPidFile={base}/slurmd.pid
SlurmctldLogFile={base}/slurmctld.log
SlurmdLogFile={base}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MinJobAge=3600
ReturnToService=2
MailProg=/bin/true
{line} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes={node} Default=YES MaxTime=INFINITE State=UP
"""
    )
    return conf, node, cpus


def _start_munged(processes: dict, base: Path) -> None:
    if _munge_works():
        return  # someone else's munged: reuse it, leave it alone
    MUNGE_SOCKET_DIR.mkdir(mode=0o755, exist_ok=True)
    shutil.chown(MUNGE_SOCKET_DIR, "munge", "munge")
    with open(base / "munged.out", "wb") as out:  # opened as root, written by munged as munge
        processes["munged"] = subprocess.Popen(
            ["/usr/sbin/munged", "--foreground", "--force"],  # force: stale socket
            user="munge",
            group="munge",
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    _wait(_munge_works, 20, "munged", processes)


def _stop(processes: dict, cluster: Cluster | None) -> None:
    if cluster is not None and "slurmctld" in processes and processes["slurmctld"].poll() is None:
        cluster.run("scancel", "--full", "--partition", "debug", check=False)
        # job processes (slurmstepd and below) are not children of slurmd: let them end first
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            out = cluster.run("squeue", "--noheader", "--states=RUNNING,COMPLETING", check=False).stdout
            if not out.strip():
                break
            time.sleep(0.5)
    for name in ("slurmd", "slurmctld", "munged"):
        proc = processes.get(name)
        if proc is None or proc.poll() is not None:
            continue
        proc.terminate()
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@contextmanager
def single_node_cluster(base: Path):
    """munged (unless one runs), slurmctld and slurmd, state under `base`; stopped and slurm.conf removed after."""
    if SLURM_CONF.exists() and not _conf_is_ours():
        raise RuntimeError(f"{SLURM_CONF} exists: this machine has a SLURM configuration of its own")
    base.mkdir(parents=True, exist_ok=True)
    processes, cluster = {}, None
    try:
        conf, node, cpus = write_conf(base)
        env = dict(os.environ, SLURM_CONF=str(conf))
        _start_munged(processes, base)
        cluster = Cluster(base=base, conf=conf, node=node, cpus=cpus, env=env, processes=processes)
        processes["slurmctld"] = subprocess.Popen(
            ["/usr/sbin/slurmctld", "-D", "-i", "-f", str(conf)],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.STDOUT,
        )
        processes["slurmd"] = subprocess.Popen(
            ["/usr/sbin/slurmd", "-D", "-f", str(conf), "-N", node],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.STDOUT,
        )

        def node_idle():
            out = cluster.run("sinfo", "--noheader", "--Node", "--format=%t", check=False).stdout.split()
            return out == ["idle"]

        _wait(node_idle, 60, "the node to be idle", processes, cluster)
        yield cluster
    finally:
        _stop(processes, cluster)
        if _conf_is_ours():
            SLURM_CONF.unlink()
