# SPDX-License-Identifier: Apache-2.0
"""Writes the hand-made part of the regression corpus (tests/fuzz/corpus/regressions/).

Every file is a malformed input that once crashed agronav, allocated by its header rather than
its size, or escaped with a message that named no file. Crashers the fuzz targets find are added
beside these by hand (the fuzz target's name is the subdirectory). Layout, one directory per kind
of input, as test_regressions.py reads it:

  cloud/*.pcd|*.ply     `agronav_plan info FILE` and `agronav_plan map FILE`
  nav2/NAME/map.yaml    a Nav2 map_server map (YAML + image)
  trees/*.csv           tree positions
  lines/*.geojson       surveyed tree lines
  tmap/*.tmap           STRANDS topological maps (`agronav_plan map FILE`)
  config/*.yaml         `agronav_plan map --config FILE` on a good tree CSV
  mapdir/NAME/*         files that replace those of a good map directory (`plan`, `info`)

Run: python tests/fuzz/make_regressions.py
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

OUT = Path(__file__).resolve().parent / "corpus" / "regressions"

PCD_HEAD = (
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    "WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"
)


def pcd(n: int, data: str, body: bytes = b"") -> bytes:
    return PCD_HEAD.format(n=n, data=data).encode() + body


def padded(head: bytes, size: int) -> bytes:
    """`head` filled with zero bytes to `size` bytes (the 161-byte files of the report)."""
    return head + b"\0" * max(0, size - len(head))


def clouds() -> dict[str, bytes]:
    good_xyz = struct.pack("<3f", 1.0, 2.0, 3.0)
    return {
        "empty.pcd": b"",
        "version_only.pcd": b"VERSION 0.7\n",
        "garbled_type.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"TYPE F F F", b"TYPE F Q F"),
        "garbled_count.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"COUNT 1 1 1", b"COUNT 1 -x 1"),
        "count_zero.pcd": pcd(1, "binary", good_xyz).replace(b"COUNT 1 1 1", b"COUNT 1 0 1"),
        "count_huge.pcd": pcd(1, "binary", good_xyz).replace(b"COUNT 1 1 1", b"COUNT 1 1 99999999"),
        "size_count_mismatch.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"SIZE 4 4 4", b"SIZE 4 4"),
        "offset_beyond_step.pcd": pcd(1, "binary", b"\0" * 9).replace(b"SIZE 4 4 4", b"SIZE 4 4 1"),
        "float_size_2.pcd": pcd(1, "binary", b"\0" * 10).replace(b"SIZE 4 4 4", b"SIZE 4 4 2"),
        "points_2e28_ascii.pcd": padded(pcd(1 << 28, "ascii", b"1 2 3\n"), 161),
        "points_2e28_binary.pcd": padded(pcd(1 << 28, "binary"), 161),
        "points_2e28_compressed.pcd": padded(
            pcd(1 << 28, "binary_compressed", struct.pack("<II", 16, 12 << 28 & 0xFFFFFFFF)), 161
        ),
        "points_2e31_binary.pcd": padded(pcd(1 << 31, "binary"), 161),
        "compressed_size_beyond_file.pcd": pcd(
            4, "binary_compressed", struct.pack("<II", 1 << 30, 48) + b"\0" * 8
        ),
        "compressed_ratio_impossible.pcd": pcd(
            1 << 24, "binary_compressed", struct.pack("<II", 4, 12 << 24) + b"\0" * 4
        ),
        "compressed_garbage.pcd": pcd(
            4, "binary_compressed", struct.pack("<II", 20, 48) + bytes(range(200, 220))
        ),
        "width_height_mismatch.pcd": pcd(2, "ascii", b"1 2 3\n4 5 6\n").replace(
            b"HEIGHT 1", b"HEIGHT 7"
        ),
        "binary_truncated.pcd": pcd(100, "binary", good_xyz * 3),
        "ascii_short_lines.pcd": pcd(3, "ascii", b"1 2 3\n4 5\n6 7 8\n"),
        # PCL ends its header at a line of white space and then read the body with no fields.
        "blank_header_line.pcd": b" \n" + pcd(2, "ascii", b"1 2 3\n4 5 6\n"),
        "crlf_blank_header_line.pcd": pcd(2, "ascii", b"1 2 3\n4 5 6\n").replace(
            b"WIDTH", b"\r\nWIDTH", 1),
        "ascii_garbage_values.pcd": pcd(2, "ascii", b"1 2 3\nx y z\n"),
        "data_unknown.pcd": pcd(1, "zip", good_xyz),
        "lowercase_key.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"FIELDS", b"FIElDS"),
        "data_upper_case.pcd": pcd(1, "BINARY", good_xyz),
        "viewpoint_empty.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"VIEWPOINT 0 0 0 1 0 0 0",
                                                                     b"VIEWPOINT"),
        "size_before_fields.pcd": pcd(1, "ascii", b"1 2 3\n").replace(
            b"FIELDS x y z\nSIZE 4 4 4", b"SIZE 4 4 4\nFIELDS x y z"),
        "fields_twice.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"FIELDS x y z",
                                                                  b"FIELDS x y z\nFIELDS a b c"),
        "no_data_line.pcd": PCD_HEAD.format(n=1, data="").encode().replace(b"DATA \n", b""),
        "points_negative.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"POINTS 1", b"POINTS -1"),
        "points_float.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"POINTS 1", b"POINTS 1.5"),
        "width_2e32.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"WIDTH 1", b"WIDTH 4294967297"),
        "no_x_field.pcd": pcd(1, "ascii", b"1 2 3\n").replace(b"FIELDS x y z", b"FIELDS a y z"),
        "x_is_integer.pcd": pcd(1, "binary", good_xyz).replace(b"TYPE F F F", b"TYPE I F F"),
        "binary_junk.pcd": bytes(range(256)) * 4,
        "header_only_comments.pcd": b"# .PCD v0.7\n" * 50,
        "ply_empty.ply": b"",
        "ply_vertex_5.8e13.ply": b"ply\nformat ascii 1.0\nelement vertex 5.8e13\n"
        b"property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n",
        "ply_vertex_2e30_binary.ply": b"ply\nformat binary_little_endian 1.0\n"
        b"element vertex 1073741824\nproperty float x\nproperty float y\nproperty float z\n"
        b"end_header\n" + good_xyz,
        "ply_no_end_header.ply": b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
        "ply_property_first.ply": b"ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\n"
        b"end_header\n1\n",
        "ply_unknown_type.ply": b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n"
        b"property float y\nproperty float z\nend_header\n1 2 3\n",
        "ply_bad_format.ply": b"ply\nformat binary_middle_endian 1.0\nelement vertex 1\n"
        b"property float x\nend_header\n",
        "ply_faces_2e9.ply": b"ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
        b"property float x\nproperty float y\nproperty float z\nelement face 2000000000\n"
        b"property list uchar int vertex_indices\nend_header\n" + good_xyz,
        "ply_no_vertex.ply": b"ply\nformat ascii 1.0\nelement face 0\n"
        b"property list uchar int vertex_indices\nend_header\n",
        "unsupported.xyz": b"1 2 3\n",
    }


def png_header(w: int, h: int) -> bytes:
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)
    chunk = struct.pack(">I", len(ihdr)) + b"IHDR" + ihdr
    return b"\x89PNG\r\n\x1a\n" + chunk + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))


def png_chunk(kind: bytes, data: bytes, crc: int | None = None) -> bytes:
    crc = zlib.crc32(kind + data) if crc is None else crc
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


def png_4x4(idat_crc: int | None = None) -> bytes:
    """A whole 4 x 4 gray PNG; `idat_crc` replaces its image data's CRC."""
    ihdr = struct.pack(">IIBBBBB", 4, 4, 8, 0, 0, 0, 0)
    idat = zlib.compress(b"".join(b"\0" + bytes([254] * 4) for _ in range(4)))
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", idat, idat_crc)
            + png_chunk(b"IEND", b""))


def png_gray(idat: bytes, depth: int = 8) -> bytes:
    """A 4 x 4 gray PNG whose image data is `idat` as given, with right CRCs."""
    ihdr = struct.pack(">IIBBBBB", 4, 4, depth, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) + png_chunk(b"IDAT", idat)
            + png_chunk(b"IEND", b""))


RADIANCE = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n"
PGM_HEADER_NUL = b"P5\n#c\r\x00\n4 4\n255\n" + bytes(16)  # a comment ends at CR too
YAML = "image: {image}\nresolution: {res}\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n" \
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
PGM_4x4 = b"P5\n4 4\n255\n" + bytes([254] * 16)


def nav2() -> dict[str, dict[str, bytes]]:
    def case(yaml: str, image: bytes | None, name: str = "map.pgm") -> dict[str, bytes]:
        files = {"map.yaml": yaml.encode()}
        if image is not None:
            files[name] = image
        return files

    good = YAML.format(image="map.pgm", res=0.05)
    png_yaml = YAML.format(image="map.png", res=0.05)
    return {
        "resolution_2e05": case(YAML.format(image="map.pgm", res="2e05"), PGM_4x4),
        "resolution_text": case(YAML.format(image="map.pgm", res="fine"), PGM_4x4),
        "resolution_negative": case(YAML.format(image="map.pgm", res="-1"), PGM_4x4),
        "pgm_1e5_square": case(good, b"P5\n100000 100000\n255\n" + b"\0" * 64),
        "png_1e5_square": case(YAML.format(image="map.png", res=0.05), png_header(100000, 100000),
                               "map.png"),
        "png_40000_square": case(YAML.format(image="map.png", res=0.05), png_header(40000, 40000),
                                 "map.png"),
        "pgm_garbled_header": case(good, b"P5\n4 x\n255\n" + b"\0" * 16),
        "pgm_truncated": case(good, b"P5\n400 400\n255\n" + b"\0" * 16),
        # OpenCV's PGM decoder refused it and printed two lines of its own to stderr
        "pgm_maxval_huge": case(good, b"P5\n4 4\n99999999\n" + b"\0" * 16),
        # libpng refused them and printed its own line to stderr (`libpng error: IDAT: CRC error`)
        "png_idat_crc": case(png_yaml, png_4x4(idat_crc=1) + b"\0" * 64, "map.png"),
        "png_truncated": case(png_yaml, png_4x4()[:-20] + b"\0" * 3, "map.png"),
        "pgm_maxval_zero": case(good, b"P5\n4 4\n0\n" + b"\0" * 16),
        # OpenCV's decoders (chosen by the first bytes, not the name) refused them and printed
        # `imread_('map.pgm'): can't read header: ...` to stderr; libpng printed its error
        "image_radiance": case(good, RADIANCE),
        "image_bmp": case(good, b"BM" + bytes(60)),
        "pgm_header_nul": case(good, PGM_HEADER_NUL),
        "pgm_value_over_maxval": case(good, b"P5\n2 2\n100\n\x00\x01\x02\xc8"),
        "pgm_plain_garbage": case(good, b"P2\n2 2\n255\n1 2 3 x\n"),
        "png_bad_deflate": case(png_yaml, png_gray(b"\x78\x9c\xff\xff"), "map.png"),
        "png_bit_depth_3": case(png_yaml, png_gray(zlib.compress(bytes(20)), depth=3),
                                "map.png"),
        "image_missing": case(good, None),
        "image_not_an_image": case(good, b"hello, map\n" * 10),
        "image_empty": case(good, b""),
        "yaml_empty": case("", PGM_4x4),
        "yaml_not_yaml": case("image: [unclosed\nresolution: {\n", PGM_4x4),
        "yaml_list": case("- 1\n- 2\n", PGM_4x4),
        "yaml_origin_short": case(good.replace("[0.0, 0.0, 0.0]", "[1, 2]"), PGM_4x4),
        "yaml_origin_text": case(good.replace("[0.0, 0.0, 0.0]", "[a, b, c]"), PGM_4x4),
        "yaml_origin_1e300": case(good.replace("[0.0, 0.0, 0.0]", "[1e300, 0, 0]"), PGM_4x4),
        "yaml_thresholds_swapped": case(
            good.replace("occupied_thresh: 0.65", "occupied_thresh: 0.1"), PGM_4x4
        ),
        "yaml_mode_bogus": case(good + "mode: fancy\n", PGM_4x4),
        "yaml_negate_text": case(good.replace("negate: 0", "negate: maybe"), PGM_4x4),
        "yaml_image_is_map": case(good.replace("image: map.pgm", "image: {a: 1}"), PGM_4x4),
        "yaml_deep_nesting": case("image: " + "[" * 20000 + "\n", PGM_4x4),
        "yaml_resolution_map": case(good.replace("resolution: 0.05", "resolution: {a: 1}"),
                                    PGM_4x4),
    }


def trees() -> dict[str, bytes]:
    return {
        "points_1e300.csv": b"x,y,radius,points\n1,2,0.1,1e300\n",
        "points_negative.csv": b"x,y,radius,points\n1,2,0.1,-5\n",
        "points_fraction.csv": b"x,y,radius,points\n1,2,0.1,2.5\n",
        "points_nan.csv": b"x,y,radius,points\n1,2,0.1,nan\n",
        "x_nan.csv": b"x,y\nnan,2\n",
        "x_text.csv": b"x,y\none,2\n",
        "no_header.csv": b"1,2\n3,4\n",
        "empty.csv": b"",
        "header_only.csv": b"x,y\n",
        "ragged.csv": b"x,y,radius\n1,2\n",
        "radius_negative.csv": b"x,y,radius\n1,2,-0.1\n",
        "binary_junk.csv": bytes(range(256)),
    }


def lines() -> dict[str, bytes]:
    line = b'{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":%s}}'
    return {
        "empty.geojson": b"",
        "not_json.geojson": b"{\"type\": \"FeatureCollection\", \"features\": [",
        "deep_nesting.geojson": b"[" * 100000 + b"]" * 100000,
        "features_number.geojson": b'{"type":"FeatureCollection","features":5}',
        "coordinates_text.geojson": line % b'[["a","b"],["c","d"]]',
        "coordinates_null.geojson": line % b"null",
        "coordinates_nested.geojson": line % b"[[[1,2]],[[3,4]]]",
        "one_point.geojson": line % b"[[1,2]]",
        "lonlat_out_of_range.geojson": b'{"type":"FeatureCollection","crs":{"type":"name",'
        b'"properties":{"name":"urn:ogc:def:crs:OGC:1.3:CRS84"}},"features":[' + (
            line % b"[[500,2],[501,3]]") + b"]}",
        "coordinates_1e308.geojson": line % b"[[1e308,1e308],[-1e308,-1e308]]",
        "geometry_string.geojson": b'{"type":"Feature","geometry":"LineString"}',
        "no_lines.geojson": b'{"type":"FeatureCollection","features":[]}',
    }


def tmaps() -> dict[str, bytes]:
    def node(name: str, x: str, y: str, edges: list[str]) -> str:
        es = "".join(f"    - action: move_base\n      edge_id: {name}_{b}\n      node: {b}\n"
                     for b in edges) or "    []\n"
        return (f"- meta:\n    map: m\n    node: {name}\n    pointset: m\n  node:\n    edges:\n"
                f"{es}    name: {name}\n    pose:\n"
                "      orientation: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}\n"
                f"      position: {{x: {x}, y: {y}, z: 0.0}}\n    verts: []\n")

    def tmap(*nodes: tuple[str, str, str, list[str]]) -> bytes:
        return "".join(node(*n) for n in nodes).encode()

    return {
        "empty.tmap": b"",
        "not_yaml.tmap": b"- meta: [\n  node: {\n",
        "scalar.tmap": b"42\n",
        "no_nodes.tmap": b"[]\n",
        "deep_nesting.tmap": b"[" * 20000 + b"]" * 20000,
        "node_without_pose.tmap": b"- meta: {map: m, node: A, pointset: m}\n"
        b"  node: {name: A, edges: []}\n",
        "position_text.tmap": tmap(("A", "abc", "1", ["B"]), ("B", "2", "1", ["A"])),
        "position_nan.tmap": tmap(("A", ".nan", "1", ["B"]), ("B", "2", "1", ["A"])),
        "position_1e308.tmap": tmap(("A", "1e308", "1", ["B"]), ("B", "-1e308", "1", ["A"])),
        "edge_to_unknown_node.tmap": tmap(("A", "0", "0", ["Z"]), ("B", "2", "0", ["A"])),
        "duplicate_names.tmap": tmap(("A", "0", "0", ["A"]), ("A", "2", "0", ["A"])),
        # Once read as a map with no name, refused later by a message naming no file.
        "edges_not_a_list.tmap": tmap(("A", "0", "0", []), ("B", "2", "0", [])).replace(
            b"    edges:\n    []\n", b"    edges: 5\n"),
    }


def configs() -> dict[str, bytes]:
    return {
        "l_max_1e-6.yaml": b"graph:\n  l_max_m: 1e-6\n",
        "omega_margin_1e6.yaml": b"graph:\n  omega_margin_m: 1e6\n",
        "d_node_negative.yaml": b"graph:\n  d_node_m: -1\n",
        "resolution_1e-9.yaml": b"grid:\n  resolution_m: 1e-9\n",
        "resolution_nan.yaml": b"grid:\n  resolution_m: .nan\n",
        "margin_inf.yaml": b"grid:\n  margin_m: .inf\n",
        "min_trunks_1e12.yaml": b"rows:\n  min_trunks: 1000000000000\n",
        "band_swapped.yaml": b"trunks:\n  band_min_m: 2.0\n  band_max_m: 1.0\n",
        "section_list.yaml": b"graph: [1, 2]\n",
        "key_is_map.yaml": b"graph:\n  ? {a: 1}\n  : 2\n",
        "section_key_is_list.yaml": b"? [graph]\n: {d_node_m: 1}\n",
        "unknown_key.yaml": b"graph:\n  l_max: 0.2\n",
        "not_yaml.yaml": b"graph: {l_max_m: [\n",
        "deep_nesting.yaml": b"graph: " + b"[" * 20000 + b"\n",
        "driving_region_text.yaml": b"graph:\n  driving_region: [[a, b], [1, 2], [3, 4]]\n",
        "driving_region_1e300.yaml": b"graph:\n  driving_region: [[1e300, 0], [1, 2], [3, 4]]\n",
    }


def mapdirs() -> dict[str, dict[str, bytes]]:
    """Replacement files for a good map directory (the test builds one from a tree CSV)."""
    good_yaml = YAML.format(image="map.pgm", res=0.05)
    return {
        "resolution_2e05": {"map.yaml": YAML.format(image="map.pgm", res="200000.0").encode()},
        "resolution_0.5": {"map.yaml": YAML.format(image="map.pgm", res="0.5").encode()},
        "origin_far_away": {"map.yaml": good_yaml.replace("[0.0, 0.0, 0.0]", "[1e8, 1e8, 0]")
                            .encode()},
        "costmap_wrong_size": {"costmap.pgm": PGM_4x4},
        # found by fuzz_mapdir: OpenCV printed its own reason to stderr before agronav's line
        "map_pgm_radiance": {"map.pgm": RADIANCE},
        "costmap_header_nul": {"costmap.pgm": PGM_HEADER_NUL},
        "costmap_1e5_square": {"costmap.pgm": b"P5\n100000 100000\n255\n" + b"\0" * 64},
        "trunks_nan": {"trunks.csv": b"x,y,radius,points\nnan,1,0.1,3\n"},
        "trunks_points_1e300": {"trunks.csv": b"x,y,radius,points\n1,1,0.1,1e300\n"},
        "trunks_bad_header": {"trunks.csv": b"x;y;r\n"},
        "graph_corridor_2e9": {"graph.geojson": b'{"type":"FeatureCollection","features":[{'
                               b'"type":"Feature","properties":{"id":0,"metadata":{"corridor":'
                               b'2147483646,"order":0}},"geometry":{"type":"Point",'
                               b'"coordinates":[1,1]}}]}'},
        "graph_corridor_int_max": {"graph.geojson": b'{"type":"FeatureCollection","features":[{'
                                   b'"type":"Feature","properties":{"id":0,"metadata":{"corridor":'
                                   b'2147483647,"order":0}},"geometry":{"type":"Point",'
                                   b'"coordinates":[1,1]}}]}'},
        "graph_id_text": {"graph.geojson": b'{"type":"FeatureCollection","features":[{'
                          b'"type":"Feature","properties":{"id":"zero"},"geometry":{"type":'
                          b'"Point","coordinates":[1,1]}}]}'},
        "graph_edge_to_nowhere": {"graph.geojson": b'{"type":"FeatureCollection","features":[{'
                                  b'"type":"Feature","properties":{"id":0},"geometry":{"type":'
                                  b'"Point","coordinates":[1,1]}},{"type":"Feature","properties":'
                                  b'{"id":1,"startid":0,"endid":9},"geometry":{"type":'
                                  b'"LineString","coordinates":[[1,1],[2,2]]}}]}'},
        "graph_not_json": {"graph.geojson": b"{{{{"},
        "graph_empty": {"graph.geojson": b""},
        "rows_trunk_out_of_range": {"rows.geojson": b'{"type":"FeatureCollection","features":[{'
                                    b'"type":"Feature","properties":{"id":0,"trunk_ids":[99999]},'
                                    b'"geometry":{"type":"LineString","coordinates":[[0,0],'
                                    b'[1,1]]}}]}'},
        "rows_trunk_ids_text": {"rows.geojson": b'{"type":"FeatureCollection","features":[{'
                                b'"type":"Feature","properties":{"id":0,"trunk_ids":"all"},'
                                b'"geometry":{"type":"LineString","coordinates":[[0,0],[1,1]]}}]}'},
        "agronav_version_text": {"agronav.yaml": b"format: agronav-map\nformat_version: one\n"},
        "agronav_not_map": {"agronav.yaml": b"format: something-else\n"},
        "agronav_l_max_1e-6": {"agronav.yaml": b"format: agronav-map\nformat_version: 1\n"
                               b"config:\n  graph:\n    l_max_m: 1e-6\n"},
        "agronav_report_garbled": {"agronav.yaml": b"format: agronav-map\nformat_version: 1\n"
                                   b"config: {}\nreport:\n  component_sizes: lots\n"},
        "agronav_stage_ms_scalar": {"agronav.yaml": b"format: agronav-map\nformat_version: 1\n"
                                    b"config: {}\nreport:\n  stage_ms: 5\n"},
        "agronav_empty": {"agronav.yaml": b""},
    }


def write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def main() -> None:
    for name, data in clouds().items():
        write(OUT / "cloud" / name, data)
    for name, files in nav2().items():
        for f, data in files.items():
            write(OUT / "nav2" / name / f, data)
    for name, data in trees().items():
        write(OUT / "trees" / name, data)
    for name, data in lines().items():
        write(OUT / "lines" / name, data)
    for name, data in tmaps().items():
        write(OUT / "tmap" / name, data)
    for name, data in configs().items():
        write(OUT / "config" / name, data)
    for name, files in mapdirs().items():
        for f, data in files.items():
            write(OUT / "mapdir" / name / f, data)


if __name__ == "__main__":
    main()
