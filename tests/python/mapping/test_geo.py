# SPDX-License-Identifier: Apache-2.0
"""Geo-referenced maps: WGS84 outputs against pyproj, origin checks, the origin in agronav.yaml."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import agronav

pyproj = pytest.importorskip("pyproj")

ROOT = Path(__file__).resolve().parents[3]
LON0, LAT0 = -0.5243, 53.2681  # Riseholme, Lincolnshire


def write_rows(path: Path, n: int = 6, spacing_m: float = 4.0, length_m: float = 60.0) -> None:
    """``n`` parallel WGS84 tree lines running north-east, with feature ids ``row-<k>``."""
    geod = pyproj.Geod(ellps="WGS84")
    features = []
    for k in range(n):
        lon_a, lat_a, _ = geod.fwd(LON0, LAT0, 135.0, 20.0 + k * spacing_m)
        lon_b, lat_b, _ = geod.fwd(lon_a, lat_a, 45.0, length_m)
        features.append({"type": "Feature", "id": f"row-{k}", "properties": {},
                         "geometry": {"type": "LineString",
                                      "coordinates": [[lon_a, lat_a], [lon_b, lat_b]]}})
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))


def map_frame(lon0: float, lat0: float) -> Any:
    """pyproj's own equirectangular projection about the origin on the sphere of the WGS84
    semi-major axis (what agronav documents), written here, not taken from agronav."""
    crs = pyproj.CRS.from_proj4(
        f"+proj=eqc +lat_ts={lat0!r} +lat_0={lat0!r} +lon_0={lon0!r} +x_0=0 +y_0=0 "
        "+R=6378137 +units=m +no_defs")
    return pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True)


def coords(doc: dict, kind: str) -> np.ndarray:
    out = []
    for f in doc["features"]:
        g = f["geometry"]
        if g["type"] != kind:
            continue
        if kind == "Point":
            out.append(g["coordinates"])
        elif kind == "LineString":
            out.extend(g["coordinates"])
        else:
            out.extend(p for part in g["coordinates"] for p in part)
    return np.asarray(out, dtype=float)


@pytest.fixture
def geo_map(tmp_path: Path) -> Path:
    write_rows(tmp_path / "rows.geojson")
    rows, labels, origin = agronav.read_tree_lines_geojson(
        tmp_path / "rows.geojson", origin_lonlat=(LON0, LAT0))
    assert origin == (LON0, LAT0)
    assert labels == [f"row-{k}" for k in range(6)]
    m = agronav.build_map_from_rows(rows)
    m.geo_origin = origin
    m.save(tmp_path / "map")
    return tmp_path


def test_wgs84_outputs_match_a_pyproj_round_trip_within_1cm(geo_map: Path) -> None:
    d = geo_map / "map"
    to_local = map_frame(LON0, LAT0)
    for metres_file, wgs_file, kinds in [
        ("graph.geojson", "graph_wgs84.geojson", ("Point", "MultiLineString")),
        ("rows.geojson", "rows_wgs84.geojson", ("LineString",)),
    ]:
        metres = json.loads((d / metres_file).read_text())
        wgs = json.loads((d / wgs_file).read_text())
        assert "crs" not in wgs  # RFC 7946: WGS84 longitude, latitude
        assert metres["crs"]["properties"]["name"] == agronav.geo_proj_string(LON0, LAT0)
        for kind in kinds:
            local, lonlat = coords(metres, kind), coords(wgs, kind)
            assert len(local) == len(lonlat) > 0
            assert np.all(np.abs(lonlat[:, 0] - LON0) < 0.01)  # longitude first
            assert np.all(np.abs(lonlat[:, 1] - LAT0) < 0.01)
            x, y = to_local.transform(lonlat[:, 0], lonlat[:, 1])
            err = np.hypot(x - local[:, 0], y - local[:, 1])
            assert err.max() < 0.01, (wgs_file, kind, err.max())
    # The row ids of the source survive in both files, and the rows come back at the surveyed
    # positions: pyproj's inverse of rows.geojson's metres gives the input's lon/lat.
    src = json.loads((geo_map / "rows.geojson").read_text())
    rows = json.loads((d / "rows_wgs84.geojson").read_text())
    assert [f["properties"]["source_id"] for f in rows["features"]] == [
        f"row-{k}" for k in range(6)]
    lon, lat = to_local.transform(*coords(json.loads((d / "rows.geojson").read_text()),
                                          "LineString").T, direction="INVERSE")
    geod = pyproj.Geod(ellps="WGS84")
    _, _, dist = geod.inv(lon, lat, *coords(src, "LineString").T)
    assert np.max(dist) < 0.01


def test_geo_origin_round_trips_through_agronav_yaml(geo_map: Path) -> None:
    loaded = agronav.OrchardMap.load(geo_map / "map")
    assert loaded.geo_origin == (LON0, LAT0)  # exact
    assert [r.source_id for r in loaded.rows] == [f"row-{k}" for k in range(6)]
    text = (geo_map / "map" / "agronav.yaml").read_text()
    assert "geo_origin:" in text and "graph_wgs84.geojson" in text
    loaded.geo_origin = None
    loaded.save(geo_map / "local")
    assert agronav.OrchardMap.load(geo_map / "local").geo_origin is None
    assert not (geo_map / "local" / "graph_wgs84.geojson").exists()


def test_bad_origins_are_refused_with_hints() -> None:
    m = agronav.build_map_from_trees(
        np.array([[x, y] for x in (0.0, 4.0, 8.0) for y in np.arange(0.0, 20.0, 2.5)]))
    with pytest.raises(ValueError, match=r"latitude must lie in \[-90, 90\]"):
        m.geo_origin = (200.0, 100.0)
    with pytest.raises(ValueError, match=r"swapped.*170\.0,53\.27"):
        m.geo_origin = (53.27, 170.0)
    with pytest.raises(ValueError, match="not finite"):
        m.geo_origin = (math.nan, 10.0)
    assert m.geo_origin is None
    with pytest.raises(ValueError, match="origin"):
        agronav.local_to_lonlat(1.0, 2.0, 10.0, 95.0)


def test_swapped_lonlat_gets_a_hint(tmp_path: Path) -> None:
    write_rows(tmp_path / "rows.geojson")
    with pytest.raises(ValueError, match="rows.geojson.*look swapped"):
        agronav.read_tree_lines_geojson(tmp_path / "rows.geojson", origin_lonlat=(LAT0, LON0))


def cli() -> Path:
    exe = Path(os.environ.get("AGRONAV_CLI", ROOT / "build" / "agronav_plan"))
    if not exe.is_file():
        pytest.skip("agronav_plan is not built in ./build")
    return exe


def test_cli_geo_origin(tmp_path: Path) -> None:
    write_rows(tmp_path / "rows.geojson")
    bad = subprocess.run([cli(), "map", tmp_path / "rows.geojson", "-o", tmp_path / "m",
                          "--geo-origin", "200,100"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert "--geo-origin '200,100'" in bad.stderr and "latitude" in bad.stderr
    swapped = subprocess.run([cli(), "map", tmp_path / "rows.geojson", "-o", tmp_path / "m",
                              "--geo-origin", f"{LAT0},{LON0}"], capture_output=True, text=True)
    assert swapped.returncode == 2 and "look swapped" in swapped.stderr
    ok = subprocess.run([cli(), "map", tmp_path / "rows.geojson", "-o", tmp_path / "m",
                         "--geo-origin", f"{LON0},{LAT0}", "--json"],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["geo_origin"] == [LON0, LAT0]
    assert agronav.OrchardMap.load(tmp_path / "m").geo_origin == (LON0, LAT0)
    assert (tmp_path / "m" / "rows_wgs84.geojson").is_file()
    info = subprocess.run([cli(), "info", tmp_path / "m"], capture_output=True, text=True)
    assert f"longitude {LON0:.8f}, latitude {LAT0:.8f}" in info.stdout
