"""The workflow on a real single-node SLURM cluster, started here, against a local run.

Needs the Debian packages munge, slurmctld, slurmd and slurm-client and root (it starts the
daemons and writes /etc/slurm/slurm.conf, where jobs' srun look for it). Skipped otherwise,
unless TRAINBRIDGE_REQUIRE_SLURM=1 (set by .ci/run), which makes a missing cluster a failure.
Every daemon it starts is stopped by PID at the end, also when the test fails.
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from wfhelpers import REPO, TEST_CONFIG, _copy_repo, smk

SLURM_CONF = Path("/etc/slurm/slurm.conf")
MARK = "# written by trainbridge tests/test_slurm.py\n"
BINARIES = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo")
HARD_TIMEOUT = 600  # s: the plugin can hang on status queries; never let it eat CI


def _missing() -> str | None:
    absent = [
        b for b in BINARIES if shutil.which(b) is None and not Path(f"/usr/sbin/{b}").exists()
    ]
    if absent:
        packages = "munge slurmctld slurmd slurm-client"
        return f"SLURM binaries missing: {', '.join(absent)} (apt-get install {packages})"
    if os.geteuid() != 0:
        return "starting slurmctld/slurmd needs root"
    if SLURM_CONF.exists() and not SLURM_CONF.read_text().startswith(MARK):
        return f"{SLURM_CONF} exists and is not ours: not touching a real cluster's config"
    return None


def _conf(state: Path) -> str:
    mem = int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**20 * 0.8)
    return MARK + "\n".join([
        "ClusterName=ci", "SlurmctldHost=localhost", "SlurmUser=root", "SlurmdUser=root",
        "AuthType=auth/munge", "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
        "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core_Memory", "MpiDefault=none",
        "MinJobAge=300", "ReturnToService=2",
        f"StateSaveLocation={state}/state", f"SlurmdSpoolDir={state}/spool",
        f"SlurmctldPidFile={state}/slurmctld.pid", f"SlurmdPidFile={state}/slurmd.pid",
        f"SlurmctldLogFile={state}/slurmctld.log", f"SlurmdLogFile={state}/slurmd.log",
        "NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 Sockets=1 CoresPerSocket=2 "
        f"ThreadsPerCore=1 RealMemory={mem} State=UNKNOWN",
        "PartitionName=debug Default=YES Nodes=localhost State=UP MaxTime=INFINITE",
    ]) + "\n"  # fmt: skip


def _pid(path: Path, timeout: float = 15.0) -> int:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if path.exists() and path.read_text().strip():
            return int(path.read_text().split()[0])
        time.sleep(0.1)
    raise RuntimeError(f"no PID file {path}")


def _stop(pids: list[int]) -> None:
    for pid in reversed(pids):
        try:
            os.kill(pid, signal.SIGTERM)
        except ProcessLookupError:
            continue
        for _ in range(50):
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                break
            time.sleep(0.1)
        else:
            os.kill(pid, signal.SIGKILL)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    reason = _missing()
    if reason:
        if os.environ.get("TRAINBRIDGE_REQUIRE_SLURM") == "1":
            pytest.fail(reason)
        pytest.skip(reason)
    state = tmp_path_factory.mktemp("slurm")
    (state / "state").mkdir()
    (state / "spool").mkdir()
    pids: list[int] = []
    SLURM_CONF.parent.mkdir(parents=True, exist_ok=True)
    SLURM_CONF.write_text(_conf(state))
    try:
        run_munge = Path("/run/munge")
        run_munge.mkdir(parents=True, exist_ok=True)
        shutil.chown(run_munge, "munge", "munge")
        if not Path("/etc/munge/munge.key").exists():
            subprocess.run(["/usr/sbin/mungekey", "--create"], check=True)
        (run_munge / "munged.pid").unlink(missing_ok=True)
        subprocess.run(["runuser", "-u", "munge", "--", "/usr/sbin/munged"], check=True,
                       timeout=30)  # fmt: skip
        pids.append(_pid(run_munge / "munged.pid"))
        subprocess.run(["slurmctld"], check=True, timeout=30)
        pids.append(_pid(state / "slurmctld.pid"))
        subprocess.run(["slurmd", "-N", "localhost"], check=True, timeout=30)
        pids.append(_pid(state / "slurmd.pid"))
        deadline = time.time() + 60
        while time.time() < deadline:
            out = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True,
                                 timeout=10).stdout.strip()  # fmt: skip
            if out == "idle":
                break
            time.sleep(0.5)
        else:
            raise RuntimeError(f"the node did not become idle: {out!r}\n"
                               f"{(state / 'slurmctld.log').read_text()[-2000:]}")  # fmt: skip
        yield state
    finally:
        _stop(pids)
        SLURM_CONF.unlink(missing_ok=True)


def _run_with_hard_timeout(cmd: list[str], cwd: Path, env: dict) -> subprocess.CompletedProcess:
    proc = subprocess.Popen(
        cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True,
    )  # fmt: skip
    try:
        out, _ = proc.communicate(timeout=HARD_TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        pytest.fail(f"the SLURM run hung for {HARD_TIMEOUT} s:\n{out[-3000:]}")
    return subprocess.CompletedProcess(cmd, proc.returncode, out, "")


def _compared() -> list[str]:
    """What the run is compared on: every study of the tiny config (its 17 points) and the
    claims. The figures, tables and checks are left out (200 -> 129 s): the figures and
    tables are local rules drawn from these files, and a check's envelope jobs are grouped
    cluster jobs as a line's bridges are, which the line's test below runs and compares."""
    import yaml

    studies = yaml.safe_load((REPO / TEST_CONFIG).read_text())["studies"]
    return [f"results/test/studies/{s}.nc" for s in studies] + ["results/test/tables/claims.md"]


@pytest.mark.workflow
def test_slurm_run_equals_local_run(cluster, tmp_path):
    (tmp_path / "local").mkdir()
    (tmp_path / "slurm").mkdir()
    local = _copy_repo(tmp_path / "local")
    smk(local, *_compared())
    remote = _copy_repo(tmp_path / "slurm")
    env = dict(os.environ, PYTHONPATH=str(remote / "src"))
    cmd = [sys.executable, "-m", "snakemake", *_compared(), "--workflow-profile",
           "workflow/profiles/slurm", "--configfile", TEST_CONFIG]  # fmt: skip
    t0 = time.perf_counter()
    proc = _run_with_hard_timeout(cmd, remote, env)
    wall = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stdout[-4000:]
    submitted = [line for line in proc.stdout.splitlines() if "submitted with SLURM jobid" in line]
    print(f"\nSLURM: {len(submitted)} cluster job(s), {wall:.1f} s wall for the tiny config")
    assert 1 <= len(submitted) <= 2  # 17 point jobs grouped (points=50) into one cluster job
    local_points = sorted(p.name for p in (local / "results/test/points").glob("*.nc"))
    remote_points = sorted(p.name for p in (remote / "results/test/points").glob("*.nc"))
    assert local_points == remote_points and len(local_points) == 17
    for name in local_points:
        with xr.open_dataset(local / "results/test/points" / name) as a, \
                xr.open_dataset(remote / "results/test/points" / name) as b:  # fmt: skip
            for var in ("u_mid", "a_mid", "a_mid_filtered", "daf_u", "a_max", "u_static"):
                np.testing.assert_array_equal(a[var].values, b[var].values, err_msg=name)
    for study in (local / "results/test/studies").glob("*.nc"):
        with (
            xr.open_dataset(study) as a,
            xr.open_dataset(remote / "results/test/studies" / study.name) as b,
        ):
            xr.testing.assert_identical(a, b)
    assert (remote / "results/test/tables/claims.md").read_text() == (
        local / "results/test/tables/claims.md").read_text()  # fmt: skip


def _files(root: Path) -> dict[str, bytes]:
    out = root / "results/test/lines/tiny_line"
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.suffix in (".csv", ".md")}  # fmt: skip


@pytest.mark.workflow
def test_slurm_line_survives_a_cancelled_job_and_equals_the_local_run(cluster, tmp_path):
    """The tiny config's 10-bridge line on the cluster (bridges grouped into one cluster
    job): the cluster job is cancelled (scancel) once it runs, the profile's retries
    resubmit it, and every summary equals the local run's byte for byte, with nothing
    half-written left."""
    (tmp_path / "local").mkdir()
    (tmp_path / "slurm").mkdir()
    local = _copy_repo(tmp_path / "local")
    smk(local, "lines")
    remote = _copy_repo(tmp_path / "slurm")
    env = dict(os.environ, PYTHONPATH=str(remote / "src"))
    cmd = [sys.executable, "-m", "snakemake", "lines", "--workflow-profile",
           "workflow/profiles/slurm", "--configfile", TEST_CONFIG]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=remote, env=env, stdout=subprocess.PIPE, text=True,
                            stderr=subprocess.STDOUT, start_new_session=True)  # fmt: skip
    cancelled = None
    try:
        deadline = time.time() + HARD_TIMEOUT
        while cancelled is None and time.time() < deadline and proc.poll() is None:
            squeue = ["squeue", "-h", "-t", "RUNNING", "-o", "%i"]
            running = subprocess.run(squeue, capture_output=True, text=True,
                                     timeout=10).stdout.split()  # fmt: skip
            logs = list((remote / "results/test/logs/lines/tiny_line").glob("B*.log"))
            if running and logs:  # the group job runs and has started a bridge
                cancelled = running[0]
                subprocess.run(["scancel", cancelled], check=True, timeout=10)
            time.sleep(0.2)
        out, _ = proc.communicate(timeout=max(1.0, deadline - time.time()))
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        pytest.fail(f"the SLURM line run hung for {HARD_TIMEOUT} s:\n{out[-3000:]}")
    assert cancelled is not None, "no cluster job was seen running:\n" + out[-3000:]
    assert proc.returncode == 0, out[-4000:]
    submitted = [line for line in out.splitlines() if "submitted with SLURM jobid" in line]
    print(f"\nSLURM line: cancelled job {cancelled}; {len(submitted)} submission(s)")
    assert len(submitted) >= 2  # the cancelled cluster job was submitted again
    assert _files(remote) == _files(local) and len(_files(local)) == 2 + 3 * 10
    leftovers = [p for p in (remote / "results").rglob("*") if ".tmp" in p.name]
    assert not leftovers, leftovers
