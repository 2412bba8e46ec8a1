"""Decoding parity with GDAL (through pyogrio) on US4MD81M, and the chart API."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import numpy as np
import pyogrio
import pyogrio.raw
import pytest
import shapely
import shapely.geometry

import encroute
from conftest import DATA, MD, NOAA

# GDAL's S-57 layers that are not chart features: the dataset description record.
GDAL_META_LAYERS = {"DSID"}


def test_the_installed_package_is_tested_not_the_source_tree() -> None:
    source = Path(__file__).parents[1] / "python"
    assert source not in Path(encroute.__file__).parents, encroute.__file__
    assert Path(encroute._encroute.__file__).suffix in {".so", ".pyd"}


@pytest.fixture(scope="module")
def gdal() -> dict[str, tuple[dict, np.ndarray, list]]:
    """Every GDAL layer of US4MD81M (updates applied, GDAL's default): meta, WKB, fields."""
    out = {}
    for name, _ in pyogrio.list_layers(MD):
        if name in GDAL_META_LAYERS:
            continue
        meta, _, geometry, fields = pyogrio.raw.read(MD, layer=name)
        out[str(name)] = (meta, geometry, fields)
    return out


def gdal_column(layer: tuple[dict, np.ndarray, list], name: str) -> np.ndarray:
    meta, _, fields = layer
    return fields[list(meta["fields"]).index(name)]


def test_feature_counts_per_class_match_gdal(chart: encroute.Chart, gdal) -> None:
    ours = Counter(f.class_ for f in chart.features())
    theirs = {name: len(gdal_column(layer, "RCID")) for name, layer in gdal.items()}
    theirs = {k: v for k, v in theirs.items() if v}
    assert dict(ours) == theirs
    assert sum(ours.values()) == 7339  # the GDAL reference in tests/data/gdal says so too
    assert chart.info["classes"] == dict(ours)


def test_attribute_values_match_gdal_on_a_sample(chart: encroute.Chart, gdal) -> None:
    checked = 0
    for cls in ["DEPARE", "BCNLAT", "LNDARE", "WRECKS", "BOYLAT", "OBSTRN", "SOUNDG", "LIGHTS"]:
        layer = gdal[cls]
        rcids = list(gdal_column(layer, "RCID"))
        ours = {f.rcid: f for f in chart.features(class_=cls)}
        meta = layer[0]
        for row in range(0, len(rcids), max(1, len(rcids) // 25)):
            f = ours[int(rcids[row])]
            assert f.lnam == gdal_column(layer, "LNAM")[row]
            for acronym, value in f.attributes.items():
                if acronym not in meta["fields"]:
                    continue
                g = gdal_column(layer, acronym)[row]
                if value is None:  # present without a value: GDAL gives null, "" or []
                    if isinstance(g, np.ndarray):
                        assert g.size == 0, (cls, f.rcid, acronym)
                    else:
                        assert g is None or g == "" or np.isnan(g), (cls, f.rcid, acronym)
                elif isinstance(value, list):
                    assert [int(x) for x in g] == value, (cls, f.rcid, acronym)
                elif isinstance(value, float):
                    assert float(g) == pytest.approx(value), (cls, f.rcid, acronym)
                else:
                    assert type(value)(g) == value, (cls, f.rcid, acronym)
                checked += 1
    assert checked > 500


def test_polygon_areas_match_gdal(chart: encroute.Chart, gdal) -> None:
    for cls in ["DEPARE", "LNDARE", "M_COVR", "SEAARE"]:
        meta, wkb, _ = gdal[cls]
        rcids = gdal_column(gdal[cls], "RCID")
        theirs = dict(zip((int(r) for r in rcids), shapely.from_wkb(wkb)))
        ours = {f.rcid: shapely.geometry.shape(f.geometry) for f in chart.features(class_=cls)}
        assert ours.keys() == theirs.keys()
        for rcid, geom in ours.items():
            g = theirs[rcid]
            assert geom.is_valid or g.is_valid is False, (cls, rcid)
            assert geom.area == pytest.approx(g.area, rel=1e-9, abs=1e-14), (cls, rcid)
            # The same region, not only the same size.
            assert geom.symmetric_difference(g).area <= 1e-9 * max(g.area, 1e-12), (cls, rcid)


def test_geometry_wkb_and_geo_interface_agree(chart: encroute.Chart) -> None:
    kinds = Counter()
    for f in chart.features():
        g = f.geometry
        if g is None:
            continue
        a = shapely.geometry.shape(g)
        b = shapely.from_wkb(g.wkb)
        assert a.geom_type == b.geom_type == g.type
        assert shapely.equals_exact(a, b, tolerance=0), f
        assert g.bounds == pytest.approx(a.bounds)
        kinds[g.type] += 1
    assert {"Point", "MultiPoint", "LineString", "Polygon"} <= set(kinds)
    soundings = next(iter(chart.features("SOUNDG"))).geometry
    assert soundings is not None and len(soundings.coordinates[0]) == 3  # lon, lat, depth


def test_features_and_geojson(chart: encroute.Chart) -> None:
    depare = list(chart.features(class_="depare"))
    assert depare and all(f.class_ == "DEPARE" and f.objl == 42 for f in depare)
    assert len(list(chart.features(42))) == len(depare)
    assert all(f.prim == "area" and f.cell == "US4MD81M" for f in depare)
    assert all(isinstance(f.attributes["DRVAL1"], float) for f in depare if "DRVAL1" in f.attributes)
    collection = json.loads(chart.to_geojson(class_="DEPARE"))
    assert collection["type"] == "FeatureCollection"
    assert len(collection["features"]) == len(depare)
    everything = json.loads(chart.to_geojson())
    assert len(everything["features"]) == len(chart)
    feature = depare[0].__geo_interface__
    assert feature["type"] == "Feature" and feature["properties"]["RCID"] == depare[0].rcid
    assert shapely.geometry.shape(feature["geometry"]).area > 0


def test_info_and_problems(chart: encroute.Chart) -> None:
    info = chart.info
    (cell,) = info["cells"]
    assert cell["name"] == "US4MD81M" and cell["update"] == 3 and len(cell["updates"]) == 3
    assert cell["scale"] == 80000
    w, s, e, n = info["bbox"]
    assert -76.7 < w < e < -75.9 and 38.3 < s < n < 39.1
    assert shapely.geometry.shape(cell["coverage"]).area > 0
    assert chart.cells == ["US4MD81M"]
    for p in chart.problems:
        assert p.severity in {"warning", "error"} and p.message and str(p)


def test_open_many_cells_a_directory_and_without_updates() -> None:
    pair = encroute.Chart.open([NOAA / "US5AK5SI" / "US5AK5SI.000", str(NOAA / "US5AK5SJ" / "US5AK5SJ.000")])
    assert pair.cells == ["US5AK5SI", "US5AK5SJ"]
    assert {f.cell for f in pair.features()} == {"US5AK5SI", "US5AK5SJ"}
    folder = encroute.Chart.open(NOAA)
    assert sorted(folder.cells) == ["US4MD81M", "US5AK5QG", "US5AK5SI", "US5AK5SJ"]
    base = encroute.Chart.open(MD, apply_updates=False)
    assert base.info["cells"][0]["update"] == 0
    noupd = sum(1 for line in open(DATA / "gdal" / "US4MD81M.000-noupd.jsonl")) - 1
    assert len(base) == noupd


def test_chart_open_reads_the_cells_in_force_as_a_portfolio_does() -> None:
    # US4NY24M is cancelled by its update 1 (DSID EDTN 0): beside a cell in force it is left
    # out, with the cancellation among the problems; alone it is refused saying why.
    lakes = DATA / "noaa-great-lakes" / "ENC_ROOT"
    cancelled, kept = lakes / "US4NY24M" / "US4NY24M.000", lakes / "US4NY2GH" / "US4NY2GH.000"
    chart = encroute.Chart.open([cancelled, kept])
    assert chart.cells == ["US4NY2GH"]
    assert any("US4NY24M is cancelled by this update" in str(p) for p in chart.problems)
    assert len(chart) == len(encroute.Chart.open(kept))
    with pytest.raises(encroute.ChartError, match="is cancelled by an update from its producer"):
        encroute.Chart.open(cancelled)
