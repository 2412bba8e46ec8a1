#!/usr/bin/env python3
"""Write the GDAL reference files that `crates/s57/tests/gdal_parity.rs` compares against.

For every NOAA cell in `tests/data/noaa/`, GDAL's S-57 driver (through pyogrio) reads every
feature layer and this script writes one JSON-lines file per cell and update mode to
`tests/data/gdal/`:

    <CELL>.000-upd.jsonl     the base cell with its update files applied (UPDATES=APPLY)
    <CELL>.000-noupd.jsonl   the base cell alone (UPDATES=IGNORE), only for cells with updates

The first line is a header: {"cell", "mode", "gdal", "pyogrio", "options", "features"}.
Every other line is one feature, with short keys to keep the files small:

    r    RCID                        o   OBJL            c   layer (class acronym)
    p    PRIM                        l   LNAM            f   LNAM_REFS (list, omitted if none)
    a    attributes set on the feature: {acronym: value}; numbers as JSON numbers (GDAL's
         typed value), text and list attributes (LIST_AS_STRING=ON, e.g. "3,1") as strings
    g    geometry type: Point, MultiPoint, LineString, MultiLineString, Polygon, MultiPolygon,
         or null when GDAL returns no geometry (the keys below are then omitted)
    n    number of positions (shapely.get_num_coordinates)
    b    bbox [west, south, east, north], degrees
    z    soundings only: [min depth, max depth] in metres
    k    number of parts (lines: chains; areas: polygons)
    ar   areas only: shapely area (planar, square degrees)
    rg   areas only: number of rings (exteriors + holes)
    rs   areas only: sum of |area| of every ring, independent of which ring GDAL makes the
         exterior (GDAL puts the ring of largest extent first and every other ring after it
         as a hole, even when it lies outside; `rs` still matches when the rings are the same)

Open options (passed to GDAL as dataset open options):
    RETURN_PRIMITIVES=OFF   feature layers only, no node/edge layers
    SPLIT_MULTIPOINT=OFF    one MultiPoint Z per SOUNDG feature, as our Geometry::Soundings
    ADD_SOUNDG_DEPTH=OFF    (only meaningful with SPLIT_MULTIPOINT=ON; depth is the Z value)
    RETURN_LINKAGES=OFF     the FSPT linkage lists are not compared
    LNAM_REFS=ON            FFPT references as LNAM_REFS
    LIST_AS_STRING=ON       list attributes as their stored text ("3,1")
    UPDATES=APPLY|IGNORE    with or without the .001… update files

Regenerate (needs `pip install pyogrio shapely numpy`):

    python3 tests/gdal/make_reference.py            # from the repository root

The files are committed; regenerate them only when the test data or the GDAL version changes,
and re-run `cargo test -p encroute-s57 --test gdal_parity` afterwards.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pyogrio
import pyogrio.raw
import shapely

ROOT = Path(__file__).resolve().parents[2]
NOAA = ROOT / "tests" / "data" / "noaa"
OUT = ROOT / "tests" / "data" / "gdal"

# FRID/FOID fields and linkage fields: not attributes.
NON_ATTRIBUTES = {
    "RCID", "PRIM", "GRUP", "OBJL", "RVER", "AGEN", "FIDN", "FIDS", "LNAM", "LNAM_REFS",
    "FFPT_RIND", "NAME_RCNM", "NAME_RCID", "ORNT", "USAG", "MASK", "DEPTH",
}

BASE_OPTIONS = {
    "RETURN_PRIMITIVES": "OFF",
    "SPLIT_MULTIPOINT": "OFF",
    "ADD_SOUNDG_DEPTH": "OFF",
    "RETURN_LINKAGES": "OFF",
    "LNAM_REFS": "ON",
    "LIST_AS_STRING": "ON",
}


def rounded(x: float, digits: int = 10) -> float:
    """Round to `digits` decimals (1e-10 degrees, far below the 1e-7 tolerance)."""
    return float(round(x, digits))


def significant(x: float) -> float:
    """Keep 12 significant digits (areas are compared relatively, to 1e-6)."""
    return float(f"{x:.12g}")


def value(v):
    """A field value as JSON, or None when GDAL left it unset (null or NaN)."""
    if v is None:
        return None
    if isinstance(v, (float, np.floating)):
        if math.isnan(v):
            return None
        f = float(v)
        return int(f) if f.is_integer() and abs(f) < 2**53 else f
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, (list, np.ndarray)):
        return ",".join(str(x) for x in v)
    return str(v)


def ring_area(coords) -> float:
    # Shoelace relative to the first vertex: with raw lon/lat (products near 10^4 for areas
    # near 10^-8) the cancellation would cost five digits.
    c = np.asarray(coords)[:, :2]
    c = c - c[0]
    x, y = c[:, 0], c[:, 1]
    return abs(float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))) / 2.0


def geometry_record(wkb) -> dict:
    if wkb is None:
        return {"g": None}
    geom = shapely.from_wkb(wkb)
    if geom is None or geom.is_empty:
        return {"g": None}
    out = {"g": geom.geom_type, "n": int(shapely.get_num_coordinates(geom))}
    out["b"] = [rounded(v) for v in geom.bounds]
    kind = geom.geom_type
    if kind == "MultiPoint" and geom.has_z:
        z = shapely.get_coordinates(geom, include_z=True)[:, 2]
        out["z"] = [rounded(float(z.min()), 6), rounded(float(z.max()), 6)]
    if kind in ("LineString", "Polygon"):
        out["k"] = 1
    elif kind.startswith("Multi"):
        out["k"] = len(geom.geoms)
    if kind in ("Polygon", "MultiPolygon"):
        polys = [geom] if kind == "Polygon" else list(geom.geoms)
        rings = [r for p in polys for r in [p.exterior, *p.interiors]]
        out["ar"] = significant(geom.area)
        out["rg"] = len(rings)
        out["rs"] = significant(sum(ring_area(r.coords) for r in rings))
    return out


def read_cell(path: Path, updates: str) -> list[dict]:
    options = dict(BASE_OPTIONS, UPDATES=updates)
    records = []
    # list_layers takes no open options; RETURN_PRIMITIVES is OFF by default, so the list
    # holds the feature layers (and DSID).
    for name, _geom_type in pyogrio.list_layers(path):
        if name == "DSID":
            continue
        meta, _fids, geoms, fields = pyogrio.raw.read(path, layer=name, **options)
        names = list(meta["fields"])
        col = {n: fields[i] for i, n in enumerate(names)}
        count = len(col["RCID"])
        for i in range(count):
            rec = {
                "r": int(col["RCID"][i]),
                "o": int(col["OBJL"][i]),
                "c": name,
                "p": int(col["PRIM"][i]),
                "l": str(col["LNAM"][i]),
            }
            refs = col.get("LNAM_REFS")
            if refs is not None and refs[i] is not None and len(refs[i]) > 0:
                rec["f"] = [str(x) for x in refs[i]]
            attrs = {}
            for n in names:
                if n in NON_ATTRIBUTES:
                    continue
                v = value(col[n][i])
                if v is not None:
                    attrs[n] = v
            rec["a"] = attrs
            rec.update(geometry_record(None if geoms is None else geoms[i]))
            records.append(rec)
    records.sort(key=lambda r: r["r"])
    return records


def write(cell: str, mode: str, records: list[dict], options: dict) -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{cell}.000-{mode}.jsonl"
    header = {
        "cell": cell,
        "mode": mode,
        "gdal": pyogrio.__gdal_version_string__,
        "pyogrio": pyogrio.__version__,
        "options": options,
        "features": len(records),
    }
    with path.open("w", encoding="utf-8") as f:
        f.write(json.dumps(header, separators=(",", ":")) + "\n")
        for rec in records:
            f.write(json.dumps(rec, separators=(",", ":"), ensure_ascii=False) + "\n")
    return path


def main() -> int:
    cells = sorted(p for p in NOAA.iterdir() if p.is_dir())
    for cell_dir in cells:
        cell = cell_dir.name
        base = cell_dir / f"{cell}.000"
        if not base.exists():
            continue
        has_updates = any(cell_dir.glob(f"{cell}.[0-9][0-9][1-9]"))
        modes = [("upd", "APPLY")] + ([("noupd", "IGNORE")] if has_updates else [])
        for mode, updates in modes:
            records = read_cell(base, updates)
            path = write(cell, mode, records, dict(BASE_OPTIONS, UPDATES=updates))
            print(f"{path.relative_to(ROOT)}: {len(records)} features, "
                  f"{path.stat().st_size / 1e6:.2f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
