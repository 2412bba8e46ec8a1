"""`plan batch` on 200 pairs of US4MD81M equals 200 single `plan route` runs, field by field.

The pairs are drawn from a seeded generator: most ends inside deep depth areas (DEPARE with
DRVAL1 >= 6 m, read with pyogrio, GDAL's S-57 driver), some anywhere in the chart's box (on
land as often as not), some outside the charts, and rows that cannot be used (a latitude
beyond 90 degrees, a word for a number, a negative draft). Rows carry their own draft, UKC or
clearance now and then, so the batch builds several grids. For a route, the batch's line is
`plan route --json` with the row's `id` and `line` added (the search's `time_ms` aside); for
a pair without a route, it holds `plan route`'s sentence and exit code.
"""

from __future__ import annotations

import csv
import json
import os
import random
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from pairs import CELL, water_points

VESSEL = {"draft": "2.5", "ukc": "0.5"}
BASE = ["--draft", "2.5", "--ukc", "0.5", "--cell", "50"]
COLUMNS = ["id", "from_lat", "from_lon", "to_lat", "to_lon", "draft", "ukc", "clearance"]


def binary() -> str:
    plan = os.environ.get("ENCROUTE_PLAN")
    if not plan:
        pytest.skip("ENCROUTE_PLAN is not set (scripts/test sets it to the release binary)")
    return plan


def make_rows() -> list[dict[str, str]]:
    rng = random.Random(17)
    water = water_points(260, rng)
    rows: list[dict[str, str]] = []

    def add(a: tuple[float, float], b: tuple[float, float], **vessel: str) -> None:
        row = {"id": f"p{len(rows):03d}", "from_lat": repr(a[0]), "from_lon": repr(a[1]), "to_lat": repr(b[0]), "to_lon": repr(b[1])}
        row.update({k: vessel.get(k, "") for k in ("draft", "ukc", "clearance")})
        rows.append(row)

    for i in range(200):
        kind = rng.random()
        a, b = water[(2 * i) % len(water)], water[(2 * i + 1) % len(water)]
        if kind < 0.62:
            vessel = {}
            if i % 5 == 0:
                vessel["draft"] = "4"
            if i % 7 == 0:
                vessel["clearance"] = "60"
            if i % 11 == 0:
                vessel["ukc"] = "1"
            add(a, b, **vessel)
        elif kind < 0.82:  # one end anywhere in the chart's box: often on land or a shoal
            add(a, (round(rng.uniform(38.35, 39.05), 5), round(rng.uniform(-76.62, -76.0), 5)))
        elif kind < 0.88:  # outside the charts
            add((round(rng.uniform(30, 35), 5), round(rng.uniform(-70, -60), 5)), b)
        elif kind < 0.92:
            add(a, b, draft="12")  # deeper than most of the bay: ends on shoals or no route
        else:
            bad = rng.choice(["lat", "word", "draft"])
            add(a, b)
            if bad == "lat":
                rows[-1]["to_lat"] = "95"
            elif bad == "word":
                rows[-1]["from_lon"] = "west"
            else:
                rows[-1]["draft"] = "-1"
    return rows


def vessels(rows: list[dict[str, str]]) -> set[tuple[float, float, float]]:
    """The distinct vessels of the rows that can be planned (draft, UKC, clearance)."""
    out = set()
    for row in rows:
        try:
            ends = [float(row[k]) for k in ("from_lat", "from_lon", "to_lat", "to_lon")]
            vessel = (float(row["draft"] or 2.5), float(row["ukc"] or 0.5), float(row["clearance"] or 0))
        except ValueError:
            continue
        if abs(ends[0]) <= 90 and abs(ends[2]) <= 90 and min(vessel) >= 0:
            out.add(vessel)
    return out


def single(plan: str, row: dict[str, str]) -> subprocess.CompletedProcess[str]:
    args = [plan, "route", str(CELL), "--from", f"{row['from_lat']},{row['from_lon']}", "--to", f"{row['to_lat']},{row['to_lon']}", "--cell", "50"]
    vessel = dict(VESSEL)
    vessel.update({k: row[k] for k in ("draft", "ukc", "clearance") if row[k]})
    for key, value in vessel.items():
        args += [f"--{key}", value]
    return subprocess.run([*args, "--json", "-q"], capture_output=True, text=True)


def without_time(doc: dict) -> dict:
    return {k: v for k, v in doc.items() if k != "time_ms"}


def test_plan_batch_equals_plan_route_row_by_row(tmp_path: Path) -> None:
    plan = binary()
    rows = make_rows()
    pairs = tmp_path / "pairs.csv"
    with pairs.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    done = subprocess.run([plan, "batch", str(pairs), str(CELL), *BASE], capture_output=True, text=True, check=True)
    lines = [json.loads(line) for line in done.stdout.splitlines()]
    assert [line["id"] for line in lines] == [row["id"] for row in rows]
    assert [line["line"] for line in lines] == list(range(2, 2 + len(rows)))
    # Several vessels: one grid each, built once.
    assert done.stderr.count("grid for draft") == len(vessels(rows)) >= 5, done.stderr

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        singles = list(pool.map(lambda row: single(plan, row), rows))
    kinds = {"route": 0, "sentence": 0, "usage": 0}
    for row, line, one in zip(rows, lines, singles):
        if one.returncode == 0:
            expected = json.loads(one.stdout)
            got = {k: v for k, v in line.items() if k not in ("id", "line")}
            assert without_time(got) == without_time(expected), row["id"]
            kinds["route"] += 1
        elif one.returncode == 2 and one.stderr.startswith("error:"):
            # A value clap refuses on the command line is a row the batch cannot use.
            assert (line["exit"], line["kind"]) == (2, "option"), (row, line)
            kinds["usage"] += 1
        else:
            sentence = one.stderr.strip().removeprefix("plan: error: ")
            assert (line["error"], line["exit"]) == (sentence, one.returncode), (row, line, one.stderr)
            assert "distance_nm" not in line
            kinds["sentence"] += 1
    # The draw gives each kind of answer many times.
    assert kinds["route"] >= 100 and kinds["sentence"] >= 30 and kinds["usage"] >= 5, kinds
    tally = done.stderr.strip().splitlines()[-1]
    assert tally.startswith(f"200 pairs in ") and f": {kinds['route']} routes (" in tally, tally
