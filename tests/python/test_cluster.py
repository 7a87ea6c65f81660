"""Design studies on a real Dask cluster: a scheduler and two workers, each its own process on 127.0.0.1 (free
ports), started by polevault_tools.cluster; the sweep is the command a user runs (scripts/sweep.py --scheduler)."""

from __future__ import annotations

import csv
import glob
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

from conftest import ROOT, SCRIPTS
from polevault_tools import fmu as pf
from polevault_tools import sweep
from polevault_tools.cluster import LocalProcessCluster

E = "pole.E"
GRID = f"{E}=30e9:45e9:16"
LAST_LINE = re.compile(r"^(\d+) cases: (\d+) succeeded, (\d+) failed, (\d+) retried$")


def _sweep_cmd(fmu_path, scheduler, out, *extra):
    return [sys.executable, str(SCRIPTS / "sweep.py"), fmu_path, "--scheduler", scheduler, "--out", str(out),
            "--no-progress", *extra]


def _sweep(fmu_path, scheduler, out, *extra, timeout=600):
    p = subprocess.run(_sweep_cmd(fmu_path, scheduler, out, *extra), cwd=ROOT, capture_output=True, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def _counts(stdout):
    m = LAST_LINE.match(stdout.strip().splitlines()[-1])
    assert m, f"no summary as the last line:\n{stdout}"
    total, ok, failed, retried = map(int, m.groups())
    return {"total": total, "succeeded": ok, "failed": failed, "retried": retried}


def _values(row):
    return {k: v for k, v in row.items() if k != "wall_time"}


@pytest.fixture(scope="module")
def cluster():
    with LocalProcessCluster(n_workers=2) as c:
        yield c


@pytest.fixture(scope="module")
def serial16(fmu_path):
    """The 16-point stiffness study in this process, without Dask."""
    cases = sweep.grid_cases([sweep.parse_grid(GRID)])
    rows = sweep.run_sweep(fmu_path, cases, executor="serial", progress=False).rows
    assert all(r["status"] == "ok" for r in rows)
    return rows


def test_the_cluster_is_a_scheduler_and_two_worker_processes_on_loopback(cluster):
    assert cluster.address.startswith("tcp://127.0.0.1:")
    assert cluster.scheduler.poll() is None
    assert len(cluster.workers) == 2 and all(p.poll() is None for p in cluster.workers)
    assert len({cluster.scheduler.pid, *(p.pid for p in cluster.workers)}) == 3


def test_16_point_study_on_the_cluster_equals_the_serial_run(cluster, serial16, fmu_path, tmp_path):
    out = tmp_path / "study.csv"
    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", GRID)
    assert code == 0, stdout + stderr
    assert _counts(stdout) == {"total": 16, "succeeded": 16, "failed": 0, "retried": 0}
    rows = sweep.read_results(str(out))
    assert [_values(r) for r in rows] == [_values(r) for r in serial16]  # identical, bit for bit (repr round-trip)
    # the FMU went to the workers as bytes, each extracted it into its own directory under the FMU's hash
    with open(fmu_path, "rb") as f:
        sha = pf.digest(f.read())
    extracted = glob.glob(os.path.join(cluster.directory, "**", "polevault-fmu", sha[:16], "modelDescription.xml"),
                          recursive=True)
    assert len(extracted) == 2, extracted


def test_a_worker_killed_mid_sweep_loses_no_case(serial16, fmu_path, tmp_path):
    out = tmp_path / "killed.csv"
    with LocalProcessCluster(n_workers=2) as c:
        p = subprocess.Popen(_sweep_cmd(fmu_path, c.address, out, "--grid", GRID), cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 300
        # rows are written as they arrive: kill a worker (nanny and process) once the first result is in the table
        while True:
            assert p.poll() is None, p.communicate()
            assert time.monotonic() < deadline, "no result in the table"
            if out.is_file() and len(out.read_text().splitlines()) >= 2:
                break
            time.sleep(0.01)
        c.kill_worker(1)
        rows_at_kill = len(out.read_text().splitlines()) - 1
        stdout, stderr = p.communicate(timeout=300)
        assert c.workers[1].poll() is not None and c.workers[0].poll() is None
    assert p.returncode == 0, stdout + stderr
    assert rows_at_kill < 16, "the sweep was over before the worker was killed"
    counts = _counts(stdout)
    assert counts["total"] == 16 and counts["succeeded"] == 16 and counts["failed"] == 0, stdout
    assert counts["retried"] >= 1, stdout
    rows = sweep.read_results(str(out))
    assert [r["case"] for r in rows] == list(range(16))  # every case, none twice
    assert [_values(r) for r in rows] == [_values(r) for r in serial16]


def test_resume_runs_no_case_twice(cluster, serial16, fmu_path, tmp_path):
    out = tmp_path / "resume.csv"
    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", GRID)
    assert code == 0, stdout + stderr
    # an interrupted sweep: 5 rows in arrival order (here 0, 7, 3, 12, 9), one of them an infrastructure error
    with open(out, newline="") as f:
        header, *rows = list(csv.reader(f))
    kept = [rows[i] for i in (0, 7, 3, 12, 9)]
    status = header.index("status")
    kept[2][status] = "error"  # case 3: its task was lost, to be run again
    with open(out, "w", newline="") as f:
        csv.writer(f).writerows([header, *kept])
    before = {int(r[0]): r for r in kept}

    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", GRID, "--resume")
    assert code == 0, stdout + stderr
    assert "ran 12 cases" in stdout and "4 already in the table" in stdout, stdout
    assert _counts(stdout)["total"] == 16
    with open(out, newline="") as f:
        after = list(csv.reader(f))[1:]
    assert [int(r[0]) for r in after] == list(range(16))
    for r in after:  # the rows already there are kept as they were (same wall time: not run again)
        if int(r[0]) in before and int(r[0]) != 3:
            assert r == before[int(r[0])]
    assert [_values(r) for r in sweep.read_results(str(out))] == [_values(r) for r in serial16]

    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", GRID, "--resume")
    assert code == 0 and "ran 0 cases" in stdout and "16 already in the table" in stdout, stdout + stderr


def test_resume_refuses_a_table_of_another_sweep(cluster, fmu_path, tmp_path):
    out = tmp_path / "other.csv"
    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", f"{E}=30e9,31e9")
    assert code == 0, stdout + stderr
    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", f"{E}=32e9,33e9", "--resume")
    assert code == 2 and "no case of this sweep" in stderr, stdout + stderr


def test_a_sweep_whose_cases_all_fail_exits_non_zero(cluster, fmu_path, tmp_path):
    out = tmp_path / "fail.csv"
    code, stdout, stderr = _sweep(fmu_path, cluster.address, out, "--grid", f"{E}=-1,-2")
    assert code == sweep.EXIT_ALL_FAILED, stdout + stderr
    assert _counts(stdout) == {"total": 2, "succeeded": 0, "failed": 2, "retried": 0}
    rows = sweep.read_results(str(out))
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert all("[ERROR]" in r["message"] and E in r["message"] for r in rows), rows  # the FMU's own message


def _port_open(address):
    host, port = address.removeprefix("tcp://").rsplit(":", 1)
    with socket.socket() as s:
        s.settimeout(1.0)
        return s.connect_ex((host, int(port))) == 0


def test_cluster_command_prints_address_and_dashboard_replaces_a_dead_worker_and_stops_cleanly(fmu_path, tmp_path):
    p = subprocess.Popen([str(SCRIPTS / "cluster.sh"), "--workers", "1", "--port", "0", "--dashboard-port", "0"],
                         cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []

    def read_until(prefix):
        deadline = time.monotonic() + 120
        while not lines or not lines[-1].startswith(prefix):
            assert time.monotonic() < deadline and p.poll() is None, "".join(lines)
            lines.append(p.stdout.readline())
        return lines[-1]

    try:
        read_until("Ctrl-C")
        info = dict(line.split(None, 1) for line in lines if line[:1].isalpha() and " " in line.strip())
        address, dashboard = info["scheduler"].strip(), info["dashboard"].strip()
        assert re.fullmatch(r"tcp://127\.0\.0\.1:\d+", address), lines
        assert re.fullmatch(r"http://127\.0\.0\.1:\d+/status", dashboard), lines
        assert urllib.request.urlopen(dashboard, timeout=30).status == 200
        assert _port_open(address)
        # the worker dies with its nanny: the command starts a new one, which runs the next sweep
        pid = int(re.search(r"pids (\d+)", info["workers"]).group(1))
        os.killpg(pid, signal.SIGKILL)
        read_until("worker-0 started again")
        code, stdout, stderr = _sweep(fmu_path, address, tmp_path / "after.csv", "--grid", f"{E}=34e9,35e9")
        assert code == 0 and _counts(stdout)["succeeded"] == 2, stdout + stderr
    finally:
        p.send_signal(signal.SIGTERM)
        rest, _ = p.communicate(timeout=60)
    assert p.returncode == 0, "".join(lines) + rest
    assert rest.strip().splitlines()[-1] == "stopped", rest
    assert not _port_open(address)
