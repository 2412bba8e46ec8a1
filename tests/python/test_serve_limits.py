"""`plan serve` facing clients that hold connections: idle sockets are closed after the idle
timeout, and a server out of file descriptors answers again once they are, instead of
timing out every request (375 idle sockets against 256 descriptors once made `/api/info`
time out for good)."""

from __future__ import annotations

import socket
import time
import urllib.parse

from serve_server import Server

IDLE_S = 2


def idle_sockets(url: str, n: int) -> list[socket.socket]:
    """`n` connections that send nothing (some may wait in the kernel's backlog)."""
    host, port = urllib.parse.urlsplit(url).netloc.rsplit(":", 1)
    return [socket.create_connection((host, int(port)), timeout=30) for _ in range(n)]


def closed_by_server(s: socket.socket) -> bool:
    s.settimeout(0.5)
    try:
        return s.recv(1) == b""
    except (TimeoutError, socket.timeout):
        return False
    except ConnectionResetError:
        return True


def test_idle_connections_are_closed_and_the_server_answers_again():
    server = Server(extra=("--idle-timeout", str(IDLE_S)), max_files=256)
    try:
        socks = idle_sockets(server.url, 300)
        time.sleep(IDLE_S + 1.5)
        start = time.monotonic()
        status, _, _ = server.request("GET", "/api/info")
        took = time.monotonic() - start
        assert status == 200
        assert took < 1.0, f"/api/info took {took:.2f} s behind 300 idle sockets"
        # The first ones were taken and timed out; the server closed them.
        assert sum(closed_by_server(s) for s in socks[:50]) == 50
        # A connection in use is not closed while the server works on its request.
        status, _, _ = server.request("POST", "/api/plan", {"from": "38.990,-76.370",
                                                            "to": "38.410,-76.349",
                                                            "vessel": {"draft": 2.5, "cell_m": 50}})
        assert status == 200
        for s in socks:
            s.close()
    finally:
        assert server.stop() == 0


def test_connections_beyond_the_limit_are_closed_at_once():
    server = Server(extra=("--connections", "8", "--idle-timeout", "30"))
    try:
        socks = idle_sockets(server.url, 12)
        time.sleep(0.5)
        closed = [closed_by_server(s) for s in socks]
        assert closed == [False] * 8 + [True] * 4
        for s in socks[:8]:
            s.close()
        time.sleep(0.3)
        status, _, _ = server.request("GET", "/api/info")
        assert status == 200
    finally:
        assert server.stop() == 0
