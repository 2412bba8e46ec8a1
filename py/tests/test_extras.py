"""The dask extra is optional: encroute never imports it, and encroute.dask says what is missing."""

from __future__ import annotations

import subprocess
import sys


def test_importing_encroute_imports_no_dask() -> None:
    code = "import sys, encroute\nprint(sorted(m for m in ('dask', 'pandas', 'distributed') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_encroute_dask_without_dask_says_what_to_install() -> None:
    # A None in sys.modules makes `import dask` fail as if dask were not installed.
    code = "\n".join(
        ["import sys", "sys.modules['dask'] = None", "try:", "    import encroute.dask", "except ImportError as e:", "    print(e)"]
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert 'pip install "encroute[dask]"' in out.stdout
