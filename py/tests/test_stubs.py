"""The type stubs describe the installed module (mypy.stubtest)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def test_stubtest_passes(tmp_path: Path) -> None:
    # Run outside the repository so that only the installed package can be imported.
    (tmp_path / "none.ini").write_text("[mypy]\n")
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "encroute", "--mypy-config-file", str(tmp_path / "none.ini")],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stdout + out.stderr
