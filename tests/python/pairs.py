"""Positions in deep water of US4MD81M, drawn from GDAL's depth areas (shared by the batch
test and the batch benchmarks)."""

from __future__ import annotations

import random
from pathlib import Path

import pyogrio.raw
import shapely

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "tests" / "data" / "noaa" / "US4MD81M" / "US4MD81M.000"


def deep_water(min_depth: float = 6.0) -> shapely.Geometry:
    """The union of the cell's depth areas (DEPARE, read with pyogrio) whose shallowest
    depth DRVAL1 is at least `min_depth` metres."""
    meta, _, wkb, fields = pyogrio.raw.read(CELL, layer="DEPARE")
    drval1 = fields[list(meta["fields"]).index("DRVAL1")]
    polys = [shapely.from_wkb(w) for w, d in zip(wkb, drval1) if w is not None and d is not None and d >= min_depth]
    return shapely.union_all(polys)


def water_points(n: int, rng: random.Random, min_depth: float = 6.0) -> list[tuple[float, float]]:
    """`n` positions (lat, lon), rounded to 1e-5 degrees, drawn uniformly in deep water."""
    area = deep_water(min_depth)
    west, south, east, north = area.bounds
    points: list[tuple[float, float]] = []
    while len(points) < n:
        lon, lat = rng.uniform(west, east), rng.uniform(south, north)
        if area.contains(shapely.Point(lon, lat)):
            points.append((round(lat, 5), round(lon, 5)))
    return points
