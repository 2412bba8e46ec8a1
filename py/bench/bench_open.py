"""Chart.open on US4MD81M plus reading every feature's geometry, against pyogrio (GDAL)
reading every layer of the same cell, in the same process. Run by hand:

    python py/bench/bench_open.py [--repeat 7]

Both sides read the base cell with its three updates applied. encroute's geometry is read
twice: as WKB (what pyogrio returns) and as ``__geo_interface__`` (Python tuples).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Callable

import pyogrio
import pyogrio.raw

import encroute

MD = Path(__file__).parents[2] / "tests" / "data" / "noaa" / "US4MD81M" / "US4MD81M.000"


def encroute_wkb() -> int:
    chart = encroute.Chart.open(MD)
    n = 0
    for f in chart.features():
        g = f.geometry
        if g is not None:
            n += len(g.wkb)
    return n


def encroute_geo_interface() -> int:
    chart = encroute.Chart.open(MD)
    n = 0
    for f in chart.features():
        g = f.geometry
        if g is not None:
            n += len(g.__geo_interface__["coordinates"])
    return n


def gdal_layers() -> int:
    n = 0
    for name, _ in pyogrio.list_layers(MD):
        _, _, wkb, _ = pyogrio.raw.read(MD, layer=name)
        if wkb is not None:  # DSID and other layers without geometry
            n += sum(len(b) for b in wkb if b is not None)
    return n


def timed(f: Callable[[], int], repeat: int) -> tuple[float, float, int]:
    f()  # warm up: file cache, imports
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    print(f"{MD.name} + updates, best / median of {args.repeat}, encroute {encroute.__version__}, "
          f"pyogrio {pyogrio.__version__} (GDAL {pyogrio.__gdal_version_string__})")
    gdal_best, gdal_med, gdal_bytes = timed(gdal_layers, args.repeat)
    print(f"  pyogrio, every layer (WKB)         {gdal_best * 1e3:8.1f} ms / {gdal_med * 1e3:8.1f} ms")
    for label, f in [("encroute open + every geometry WKB", encroute_wkb),
                     ("encroute open + __geo_interface__ ", encroute_geo_interface)]:
        best, med, _ = timed(f, args.repeat)
        print(f"  {label} {best * 1e3:8.1f} ms / {med * 1e3:8.1f} ms   "
              f"{gdal_best / best:5.1f}× faster (best), {gdal_med / med:5.1f}× (median)")
    ours = encroute_wkb()
    print(f"  WKB bytes: encroute {ours:,}, GDAL {gdal_bytes:,}")


if __name__ == "__main__":
    main()
