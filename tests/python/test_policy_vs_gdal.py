"""The area policy and the zone-of-confidence margin of `plan route`, checked on GDAL's geometry.

On US4MD81M (read with pyogrio, GDAL's S-57 driver): the demo's main route, planned with the
defaults, meets no marine farm (MARCUL) and no area of any class whose RESTRN holds 7 (entry
prohibited) or 14 (area to be avoided), and keeps out of the military practice areas where
entry is restricted (MIPARE RESTRN 8, cost x 3), which `--allow MIPARE,RESTRN=8` brings back.
With `--zoc-margin`, wherever the route meets a depth area inside an M_QUAL area, the depth
area's DRVAL1 less the depth uncertainty of that M_QUAL's CATZOC is at least the safety depth.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import pyogrio
import pyogrio.raw
import pytest
import shapely
from shapely.geometry import LineString

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "tests" / "data" / "noaa" / "US4MD81M" / "US4MD81M.000"
FROM, TO = "38.990,-76.370", "38.410,-76.349"
# CATZOC -> (fixed m, share of depth): the table of encroute_grid::zoc (D and U taken alike).
UNCERTAINTY = {1: (0.5, 0.01), 2: (1.0, 0.02), 3: (1.0, 0.02), 4: (2.0, 0.05), 5: (2.5, 0.10), 6: (2.5, 0.10)}


def plan(tmp_path: Path, name: str, *extra: str) -> tuple[LineString, dict]:
    binary = os.environ.get("ENCROUTE_PLAN")
    if not binary:
        pytest.skip("ENCROUTE_PLAN is not set (scripts/test sets it to the release binary)")
    out = tmp_path / f"{name}.geojson"
    args = [binary, "route", str(CELL), "--from", FROM, "--to", TO, "--cell", "50", "-q", "--json", "--out", str(out), *extra]
    done = subprocess.run(args, capture_output=True, text=True, check=True)
    report = json.loads(done.stdout)
    doc = json.loads(out.read_text())
    line = next(f for f in doc["features"] if f["geometry"]["type"] == "LineString")
    return LineString(line["geometry"]["coordinates"]), report


def layer(name: str) -> list[tuple[shapely.Geometry, dict]]:
    meta, _, wkb, fields = pyogrio.raw.read(CELL, layer=name)
    names = list(meta["fields"])
    out = []
    for i, w in enumerate(wkb):
        if w is None:
            continue
        out.append((shapely.from_wkb(w), {n: fields[k][i] for k, n in enumerate(names)}))
    return out


def restrn(props: dict) -> set[int]:
    value = props.get("RESTRN")
    if value is None:
        return set()
    return {int(v) for v in re.findall(r"\d+", str(value))}


CLASSES_WITH_RESTRN = ["RESARE", "MIPARE", "CBLARE", "PIPARE", "ACHARE", "CTNARE", "DMPGRD", "MARCUL", "FAIRWY", "DRGARE"]


def layers_present() -> set[str]:
    return {name for name, _ in pyogrio.list_layers(CELL)}


def test_the_default_route_meets_no_marine_farm_and_no_prohibited_area(tmp_path: Path) -> None:
    line, report = plan(tmp_path, "default", "--draft", "2.5", "--ukc", "0.5")
    farms = [g for g, _ in layer("MARCUL")]
    assert len(farms) == 9, "GDAL reads 6 farm polygons and 3 points"
    assert not any(line.intersects(g) for g in farms)
    present = layers_present()
    prohibited = [
        (name, g)
        for name in CLASSES_WITH_RESTRN
        if name in present
        for g, p in layer(name)
        if restrn(p) & {7, 14}
    ]
    assert prohibited, "GDAL finds the RESTRN 7 area"
    assert not any(line.intersects(g) for _, g in prohibited)
    practice = [g for g, p in layer("MIPARE") if 8 in restrn(p)]
    assert len(practice) == 3
    assert not any(line.intersects(g) for g in practice)
    # The report says the same: no military practice area crossed.
    assert not [a for a in report["areas"] if a["class"] == "MIPARE" and a["crossed"]]

    allowed, allowed_report = plan(tmp_path, "allowed", "--draft", "2.5", "--ukc", "0.5", "--allow", "MIPARE,RESTRN=8")
    assert any(allowed.intersects(g) for g in practice)
    assert allowed_report["distance_nm"] < report["distance_nm"] - 1.0
    assert [a for a in allowed_report["areas"] if a["class"] == "MIPARE" and a["crossed"]]


def test_the_zoc_margin_keeps_the_larger_safety_depth_in_each_zone(tmp_path: Path) -> None:
    draft = 3.0
    line, report = plan(tmp_path, "margin", "--draft", str(draft), "--zoc-margin")
    plain, _ = plan(tmp_path, "plain", "--draft", str(draft))
    quality = [(g, int(p["CATZOC"])) for g, p in layer("M_QUAL") if p.get("CATZOC") not in (None, "")]
    assert {z for _, z in quality} >= {1, 2, 3, 4, 6}
    depths = [(g, p["DRVAL1"]) for g, p in layer("DEPARE") if p.get("DRVAL1") is not None]
    met = 0
    for area, drval1 in depths:
        if not line.intersects(area):
            continue
        part = line.intersection(area)
        for zone, catzoc in quality:
            if part.intersects(zone):
                fixed, share = UNCERTAINTY[catzoc]
                assert drval1 - (fixed + share * abs(drval1)) >= draft - 1e-9, (drval1, catzoc)
                met += 1
    assert met > 5, f"the route met only {met} depth area / zone pairs"
    # Without the margin the same vessel takes water the margin refuses, on a route no longer.
    violations = 0
    for area, drval1 in depths:
        if plain.intersects(area):
            for zone, catzoc in quality:
                fixed, share = UNCERTAINTY[catzoc]
                if plain.intersection(area).intersects(zone) and drval1 - (fixed + share * abs(drval1)) < draft:
                    violations += 1
    assert violations > 0
    # Each leg names its zones of confidence.
    assert report["legs"] and all(leg["zoc"] for leg in report["legs"])
