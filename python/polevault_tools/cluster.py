"""A Dask cluster on this machine that the user can see: one scheduler and N workers, each its own process (as on
a real cluster), listening on 127.0.0.1 only.

    polevault-cluster --workers 2            # or scripts/cluster.sh --workers 2

prints the scheduler's address and the dashboard's URL and runs until Ctrl-C or SIGTERM, then stops the workers
and the scheduler cleanly. A worker process that dies is restarted by its nanny; a worker whose nanny died too is
started anew. `LocalProcessCluster` is the same from Python (the tests use it).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time


class ClusterError(RuntimeError):
    pass


class LocalProcessCluster:
    """A scheduler and `n_workers` workers (1 thread each), started as separate processes by the `dask scheduler`
    and `dask worker` programs of this environment. Port 0 means a free port chosen by the system."""

    def __init__(
        self,
        n_workers: int = 2,
        host: str = "127.0.0.1",
        port: int = 0,
        dashboard_port: int = 0,
        nthreads: int = 1,
        nanny: bool = True,
        directory: str | None = None,
    ):
        self.n_workers, self.host, self.port, self.dashboard_port = n_workers, host, port, dashboard_port
        self.nthreads, self.nanny = nthreads, nanny
        self._own_dir = directory is None
        self.directory = directory or tempfile.mkdtemp(prefix="polevault-cluster-")
        self.scheduler_file = os.path.join(self.directory, "scheduler.json")
        self.scheduler: subprocess.Popen | None = None
        self.workers: list[subprocess.Popen | None] = []
        self.address: str | None = None
        self.dashboard: str | None = None
        self._started = 0

    # --- processes ---------------------------------------------------------------------------------------------
    def _spawn(self, args: list[str], log: str) -> subprocess.Popen:
        out = open(os.path.join(self.directory, log), "ab")
        try:
            # a process group of its own: stopping (or killing) a worker reaches its nanny and the worker process
            return subprocess.Popen(
                [sys.executable, "-m", *args], stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                start_new_session=True,
            )
        finally:
            out.close()

    def _log_tail(self, log: str, n: int = 3000) -> str:
        try:
            with open(os.path.join(self.directory, log), "rb") as f:
                return f.read()[-n:].decode("utf-8", "replace")
        except OSError:
            return ""

    def start_worker(self, i: int) -> subprocess.Popen:
        args = [
            "distributed.cli.dask_worker", self.address,
            "--name", f"worker-{i}",
            "--nthreads", str(self.nthreads),
            "--nworkers", "1",
            "--host", self.host,
            "--dashboard-address", f"{self.host}:0",
            "--local-directory", os.path.join(self.directory, f"worker-{i}"),
        ]
        if not self.nanny:
            args.append("--no-nanny")
        p = self._spawn(args, f"worker-{i}.log")
        while len(self.workers) <= i:
            self.workers.append(None)
        self.workers[i] = p
        self._started += 1
        return p

    def start(self, timeout: float = 120.0) -> "LocalProcessCluster":
        self.scheduler = self._spawn(
            [
                "distributed.cli.dask_scheduler",
                "--host", self.host,
                "--port", str(self.port),
                "--dashboard-address", f"{self.host}:{self.dashboard_port}",
                "--scheduler-file", self.scheduler_file,
            ],
            "scheduler.log",
        )
        deadline = time.monotonic() + timeout
        info = None
        while info is None:
            if self.scheduler.poll() is not None:
                raise ClusterError(f"the scheduler exited ({self.scheduler.returncode}):\n{self._log_tail('scheduler.log')}")
            if time.monotonic() > deadline:
                self.stop()
                raise ClusterError(f"the scheduler did not start in {timeout} s:\n{self._log_tail('scheduler.log')}")
            try:
                with open(self.scheduler_file) as f:
                    info = json.load(f)
            except (OSError, ValueError):
                time.sleep(0.1)
        self.address = info["address"]
        dash = (info.get("services") or {}).get("dashboard")
        self.dashboard = f"http://{self.host}:{dash}/status" if dash else None
        for i in range(self.n_workers):
            self.start_worker(i)
        self.wait_for_workers(self.n_workers, timeout=max(1.0, deadline - time.monotonic()))
        return self

    def wait_for_workers(self, n: int, timeout: float = 120.0) -> None:
        from distributed import Client

        try:
            with Client(self.address, timeout=timeout) as c:
                c.wait_for_workers(n, timeout=timeout)
        except Exception as e:
            logs = "\n".join(self._log_tail(f"worker-{i}.log", 1500) for i in range(len(self.workers)))
            self.stop()
            raise ClusterError(f"{n} workers did not join {self.address}: {e}\n{logs}") from e

    def kill_worker(self, i: int) -> None:
        """Kills worker i (its nanny and its worker process) at once, as a crashed machine would."""
        p = self.workers[i]
        if p is not None and p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()

    @staticmethod
    def _terminate(p: subprocess.Popen | None, grace: float) -> None:
        if p is None or p.poll() is not None:
            return
        try:
            os.killpg(p.pid, signal.SIGTERM)
        except ProcessLookupError:
            return
        try:
            p.wait(grace)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()

    def stop(self, grace: float = 15.0) -> None:
        """Stops the workers (SIGTERM: they close their connections and their nanny), then the scheduler; what is
        still running after `grace` seconds is killed."""
        for p in self.workers:
            self._terminate(p, grace)
        self._terminate(self.scheduler, grace)
        # a worker process whose nanny was killed is in the same process group; make sure none is left
        for p in [*self.workers, self.scheduler]:
            if p is not None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except (ProcessLookupError, PermissionError):
                    pass
        if self._own_dir:
            shutil.rmtree(self.directory, ignore_errors=True)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="polevault-cluster", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--threads", type=int, default=1, help="threads per worker (default 1: one case at a time)")
    ap.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    ap.add_argument("--port", type=int, default=8786, help="scheduler port (default 8786; 0: any free port)")
    ap.add_argument("--dashboard-port", type=int, default=8787, help="dashboard port (default 8787; 0: any free)")
    ap.add_argument("--no-nanny", action="store_true", help="workers without a nanny (not restarted if they die)")
    ap.add_argument("--keep-logs", metavar="DIR", help="keep the logs (and the workers' directories) in DIR")
    a = ap.parse_args(argv)
    if a.keep_logs:
        os.makedirs(a.keep_logs, exist_ok=True)

    stopping = []

    def on_signal(signum, frame):
        stopping.append(signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    cluster = LocalProcessCluster(
        a.workers, host=a.host, port=a.port, dashboard_port=a.dashboard_port, nthreads=a.threads,
        nanny=not a.no_nanny, directory=a.keep_logs,
    )
    try:
        cluster.start()
    except ClusterError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    print(f"scheduler  {cluster.address}")
    print(f"dashboard  {cluster.dashboard or 'none (bokeh is not installed)'}")
    pids = ", ".join(str(p.pid) for p in cluster.workers)
    print(f"workers    {a.workers} processes (pids {pids}), {a.threads} thread(s) each; logs in {cluster.directory}")
    print(f"sweep      polevault-sweep PoleVault.fmu --grid pole.E=30e9:45e9:16 --scheduler {cluster.address}")
    print("Ctrl-C (or SIGTERM) stops the cluster.", flush=True)
    code = 0
    try:
        while not stopping:
            time.sleep(0.5)
            if cluster.scheduler.poll() is not None:
                print(f"error: the scheduler exited ({cluster.scheduler.returncode})", file=sys.stderr)
                code = 1
                break
            for i, p in enumerate(cluster.workers):
                if p is not None and p.poll() is not None and not stopping:
                    print(f"worker-{i} exited ({p.returncode}): starting it again", flush=True)
                    p = cluster.start_worker(i)
                    print(f"worker-{i} started again (pid {p.pid})", flush=True)
    finally:
        print("stopping the workers and the scheduler ...", flush=True)
        cluster.stop()
        print("stopped")
    return code


if __name__ == "__main__":
    sys.exit(main())
