"""Shared helpers of the benchmark scripts: generated sections of docs/BENCHMARKS.md, the
machine description, and small formatting functions.

A generated section sits between two marker comments,

    <!-- BEGIN generated:NAME -->
    ...
    <!-- END generated:NAME -->

and is replaced whole on every run; everything outside the markers is hand-written and kept.
"""

from __future__ import annotations

import os
import platform
import re
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "BENCHMARKS.md"
RESULTS = REPO / "target" / "bench-results"


def replace_section(name: str, body: str, doc: Path = DOC) -> None:
    """Puts `body` between the markers of section `name` in `doc`.

    A section whose markers are missing is appended at the end of the document, so a first
    run on a document without markers still records every table.
    """
    text = doc.read_text(encoding="utf-8") if doc.exists() else "# Benchmarks\n"
    begin, end = f"<!-- BEGIN generated:{name} -->", f"<!-- END generated:{name} -->"
    block = f"{begin}\n{body.rstrip()}\n{end}"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.DOTALL)
    if pattern.search(text):
        text = pattern.sub(lambda _m: block, text, count=1)
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    doc.write_text(text, encoding="utf-8")


def uptime() -> str:
    """`uptime`'s line (load averages over 1, 5 and 15 minutes)."""
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        one, five, fifteen = os.getloadavg()
        return f"load average: {one:.2f}, {five:.2f}, {fifteen:.2f}"


def machine() -> dict[str, str]:
    """CPU model, logical CPUs, memory, kernel and Python of this machine."""
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "unknown"
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                mem = f"{int(line.split()[1]) / 1024 / 1024:.1f} GiB"
                break
    except (OSError, ValueError, IndexError):
        pass
    return {
        "cpu": model,
        "nproc": str(os.cpu_count() or "unknown"),
        "memory": mem,
        "kernel": platform.release(),
        "python": platform.python_version(),
    }


def ms(seconds: float) -> str:
    """A duration in milliseconds with 3 significant figures (at least 0 decimals)."""
    v = seconds * 1e3
    if v != v:  # NaN
        return "–"
    if v >= 100:
        return f"{v:,.0f}"
    if v >= 10:
        return f"{v:.1f}"
    return f"{v:.2f}"


def ratio(x: float) -> str:
    """A ratio like `12.3×` (two significant decimals below 10)."""
    if x != x or x in (float("inf"), float("-inf")):
        return "–"
    return f"{x:.1f}×" if x >= 10 else f"{x:.2f}×"


def table(header: list[str], rows: list[list[str]]) -> str:
    """A GitHub markdown table."""
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)
