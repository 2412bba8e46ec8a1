"""`plan serve` started for a test: the release binary (ENCROUTE_PLAN) on a free loopback port,
stopped with SIGTERM at the end; HTTP with the standard library only."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import urllib.error
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "tests/data/noaa/US4MD81M/US4MD81M.000"
VESSEL = {"draft": 2.5, "ukc": 0.5, "cell_m": 50}


def plan_binary() -> str:
    plan = os.environ.get("ENCROUTE_PLAN")
    if not plan:
        pytest.skip("ENCROUTE_PLAN (the release plan binary) is not set; scripts/test sets it")
    return plan


class Server:
    """A running `plan serve CHART --port 0`; `url` is the address it printed."""

    def __init__(self, *charts: Path, extra: tuple[str, ...] = (), env: dict | None = None,
                 max_files: int | None = None):
        """`max_files` limits the server's file descriptors (`ulimit -n`)."""
        def limit():
            if max_files is not None:
                import resource
                resource.setrlimit(resource.RLIMIT_NOFILE, (max_files, max_files))
        self.proc = subprocess.Popen(
            [plan_binary(), "serve", *map(str, charts or (CELL,)), "--port", "0", *extra],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, **(env or {})},
            preexec_fn=limit if max_files is not None else None,
        )
        line = self.proc.stdout.readline().strip()
        if not line.startswith("http://"):
            self.proc.kill()
            raise RuntimeError(f"plan serve did not start: {line!r} {self.proc.stderr.read()}")
        self.url = line

    def request(self, method: str, path: str, body=None, raw: bytes | None = None,
                headers: dict | None = None):
        """(status, headers, body bytes); `headers` are sent besides (or instead of) urllib's."""
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        req = urllib.request.Request(self.url.rstrip("/") + path, data=data, method=method,
                                     headers=headers or {})
        if data is not None:
            req.add_header("Content-Type", "application/json")
        try:
            with urllib.request.urlopen(req, timeout=300) as r:
                return r.status, dict(r.headers), r.read()
        except urllib.error.HTTPError as e:
            return e.code, dict(e.headers), e.read()

    def json(self, method: str, path: str, body=None):
        status, _, data = self.request(method, path, body)
        return status, json.loads(data)

    def rss_kib(self) -> int:
        for line in Path(f"/proc/{self.proc.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
        return 0

    def stop(self) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=30)
        finally:
            self.proc.stdout.close()
            self.proc.stderr.close()


def plan_route_json(*args: str) -> dict:
    """`plan route CELL … --json` (exit 0 expected)."""
    run = subprocess.run(
        [plan_binary(), "route", str(CELL), *args, "--json", "--quiet"],
        cwd=ROOT, capture_output=True, text=True, check=False,
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


def plan_route_error(*args: str) -> tuple[int, str]:
    """`plan route CELL …` expected to fail: (exit code, the sentence after 'plan: error: ')."""
    run = subprocess.run(
        [plan_binary(), "route", str(CELL), *args, "--quiet"],
        cwd=ROOT, capture_output=True, text=True, check=False,
    )
    assert run.returncode != 0
    return run.returncode, run.stderr.strip().removeprefix("plan: error: ")


def vessel_args(v: dict) -> list[str]:
    args = ["--draft", str(v["draft"]), "--ukc", str(v.get("ukc", 0))]
    if "cell_m" in v:
        args += ["--cell", str(v["cell_m"])]
    if "clearance" in v:
        args += ["--clearance", str(v["clearance"])]
    return args
