# SPDX-License-Identifier: Apache-2.0
"""Map images, which agronav decodes itself (PGM P5 and P2, PNG through libpng).

Every PNG colour type, bit depth, palette, tRNS transparency and Adam7 interlacing, and PGMs of
several maximum gray values, are written here byte by byte from random pixels. The grid read back
must be what map_server's rule gives for those pixels: the gray value (Rec. 601 luma of colour,
16-bit samples / 257) in raw mode, and transparency as unknown in trinary mode.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
import pytest

import agronav

ADAM7 = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
         (0, 1, 1, 2)]
SAMPLES = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}  # PNG colour type → samples per pixel


def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(px: np.ndarray, color_type: int, depth: int, interlace: bool = False,
        plte: bytes = b"", trns: bytes = b"") -> bytes:
    """A PNG of `px` (rows, columns, samples), every row with filter type 0."""
    def rows(img: np.ndarray) -> bytes:
        out = b""
        for row in img:
            flat = row.reshape(-1).astype(np.uint32)
            if depth == 16:
                packed = flat.astype(">u2").tobytes()
            elif depth == 8:
                packed = flat.astype(np.uint8).tobytes()
            else:  # 1, 2 or 4 bits, the most significant first
                bits = (flat[:, None] >> np.arange(depth - 1, -1, -1)) & 1
                packed = np.packbits(bits.reshape(-1).astype(np.uint8)).tobytes()
            out += b"\0" + packed
        return out

    if interlace:
        raw = b"".join(rows(px[y0::dy, x0::dx]) for x0, y0, dx, dy in ADAM7
                       if px[y0::dy, x0::dx].size)
    else:
        raw = rows(px)
    h, w = px.shape[:2]
    ihdr = struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, int(interlace))
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
    if plte:
        out += chunk(b"PLTE", plte)
    if trns:
        out += chunk(b"tRNS", trns)
    return out + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def lround(x: np.ndarray) -> np.ndarray:
    """C's lround for non-negative values (numpy's round goes to even)."""
    f = np.floor(x)
    return (f + (x - f >= 0.5)).astype(np.int64)


def luma(bgr: np.ndarray) -> np.ndarray:
    """agronav's gray of a colour pixel, in its order of operations."""
    return lround(0.114 * bgr[..., 0] + 0.587 * bgr[..., 1] + 0.299 * bgr[..., 2])


def grids(tmp: Path, name: str, image: bytes) -> tuple[np.ndarray, np.ndarray]:
    """The grid of `image` in raw and in trinary mode, image row 0 first."""
    (tmp / name).write_bytes(image)
    out = []
    for mode in ("raw", "trinary"):
        yaml = tmp / f"{mode}.yaml"
        yaml.write_text(f"image: {name}\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                        f"occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: {mode}\n")
        grid, _ = agronav.read_nav2_map(yaml)
        out.append(np.flipud(grid.data))  # the grid's row 0 is the bottom of the image
    return out[0], out[1]


def expected(gray: np.ndarray, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    raw = np.where(gray <= 100, gray, -1)
    occ = np.float32(1.0) - gray.astype(np.float32) / np.float32(255.0)
    tri = np.where(occ >= np.float32(0.65), 100, np.where(occ <= np.float32(0.196), 0, -1))
    tri = np.where(alpha < 255, -1, tri)
    return raw.astype(np.int8), tri.astype(np.int8)


def sample8(v: np.ndarray, depth: int) -> np.ndarray:
    """A gray or alpha sample as the 8-bit value agronav's rule sees."""
    if depth == 16:
        return lround(v / 257.0)
    return v * (255 // (2**depth - 1))


CASES = [(ct, d) for ct, depths in {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8),
                                    4: (8, 16), 6: (8, 16)}.items() for d in depths]


@pytest.mark.parametrize("interlace", [False, True], ids=["progressive", "adam7"])
@pytest.mark.parametrize("color_type,depth", CASES, ids=[f"type{c}_{d}bit" for c, d in CASES])
def test_every_kind_of_png_reads_as_its_pixels(tmp_path, color_type, depth, interlace):
    rng = np.random.default_rng(100 * color_type + depth + 7 * interlace)
    h, w = int(rng.integers(1, 23)), int(rng.integers(1, 23))
    top = 2**depth - 1
    plte = trns = b""
    if color_type == 3:
        entries = int(rng.integers(1, 2**depth + 1))
        palette = rng.integers(0, 256, size=(entries, 3))
        px = rng.integers(0, entries, size=(h, w, 1))
        plte = palette.astype(np.uint8).tobytes()
        alphas = rng.choice([0, 128, 255], size=int(rng.integers(0, entries + 1)))
        trns = alphas.astype(np.uint8).tobytes()
        rgb = palette[px[..., 0]]
        gray = luma(rgb[..., ::-1].astype(np.float64))
        alpha_of = np.full(entries, 255)
        alpha_of[:len(alphas)] = alphas
        alpha = alpha_of[px[..., 0]]
    else:
        px = rng.integers(0, top + 1, size=(h, w, SAMPLES[color_type]))
        px[0, 0, :] = top  # at least one opaque white pixel ...
        if h * w > 1:  # ... and one opaque black one
            flat = px.reshape(-1, px.shape[2])
            flat[1, :] = 0
            if color_type in (4, 6):
                flat[1, -1] = top
        if color_type in (0, 4):
            gray = sample8(px[..., 0], depth)
        else:
            gray = luma(px[..., 2::-1].astype(np.float64) / (257.0 if depth == 16 else 1.0))
        alpha = sample8(px[..., -1], depth) if color_type in (4, 6) else np.full((h, w), 255)
        if color_type == 2 and rng.random() < 0.5:  # one colour made transparent by tRNS
            key = px[int(rng.integers(0, h)), int(rng.integers(0, w))]
            trns = struct.pack(">HHH", *(int(k) for k in key))
            alpha = np.where((px == key).all(axis=2), 0, 255)
    raw, tri = grids(tmp_path, "map.png", png(px, color_type, depth, interlace, plte, trns))
    want_raw, want_tri = expected(gray, alpha)
    np.testing.assert_array_equal(raw, want_raw)
    np.testing.assert_array_equal(tri, want_tri)


@pytest.mark.parametrize("maxval", [1, 100, 255, 256, 1000, 65535])
@pytest.mark.parametrize("plain", [False, True], ids=["P5", "P2"])
def test_pgm_of_any_maximum_gray_value_reads_as_its_pixels(tmp_path, maxval, plain):
    rng = np.random.default_rng(maxval + plain)
    h, w = int(rng.integers(1, 30)), int(rng.integers(1, 30))
    v = rng.integers(0, maxval + 1, size=(h, w))
    header = f"P{2 if plain else 5}\n# made by agronav's tests\n{w} {h}\n{maxval}\n".encode()
    if plain:
        lines = [" ".join(str(x) for x in row) + ("  # a row\n" if r % 3 else "\n")
                 for r, row in enumerate(v)]
        body = "".join(lines).encode()
    else:
        body = v.astype(">u2" if maxval > 255 else np.uint8).tobytes()
    # Samples scale to 0..255 (maxval < 256) or 0..65535, rounded to nearest.
    full = 255 if maxval < 256 else 65535
    scaled = (2 * v * full + maxval) // (2 * maxval)
    gray = scaled if full == 255 else lround(scaled / 257.0)
    raw, tri = grids(tmp_path, "map.pgm", header + body)
    want_raw, want_tri = expected(gray, np.full((h, w), 255))
    np.testing.assert_array_equal(raw, want_raw)
    np.testing.assert_array_equal(tri, want_tri)


def png_of(w: int, h: int, depth: int, idat: bytes) -> bytes:
    """A gray PNG whose image data is `idat` as given."""
    ihdr = struct.pack(">IIBBBBB", w, h, depth, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", idat)
            + chunk(b"IEND", b""))


BAD_IMAGES = {
    # OpenCV picks its decoder by the first bytes: its HDR decoder printed "can't read data"
    "radiance.pgm": (b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n", "neither a PGM"),
    "map.bmp": (b"BM" + bytes(60), "neither a PGM"),
    "nul.pgm": (b"P5\n#c\r\x00\n4 4\n255\n" + bytes(16), "where the width should be"),
    "glued.pgm": (b"P54 4\n255\n" + bytes(16), "not followed by white space"),
    "over.pgm": (b"P5\n2 2\n100\n\x00\x01\x02\xc8", "above the maximum gray value 100"),
    "letters.pgm": (b"P2\n2 2\n255\n1 2 3 x\n", "where the next pixel value should be"),
    "short.pgm": (b"P2\n2 2\n255\n1 2 3\n", "ends before the next pixel value"),
    "glued_value.pgm": (b"P2\n2 2\n255\n1 2 3 4x\n", "ends a pixel value"),
    # the CRCs are right: libpng itself finds the bad deflate stream and the bad bit depth
    "zlib.png": (png_of(4, 4, 8, b"\x78\x9c\xff\xff"), "not a valid PNG"),
    "depth3.png": (png_of(4, 4, 3, zlib.compress(bytes(20))), "not a valid PNG"),
}


@pytest.mark.parametrize("name", sorted(BAD_IMAGES))
def test_a_bad_image_is_refused_naming_it_and_why(tmp_path, name):
    data, why = BAD_IMAGES[name]
    (tmp_path / name).write_bytes(data)
    yaml = tmp_path / "m.yaml"
    yaml.write_text(f"image: {name}\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(ValueError, match="m.yaml") as e:
        agronav.read_nav2_map(yaml)
    assert name in str(e.value) and why in str(e.value), str(e.value)


def test_libpng_warnings_stay_off_stderr(tmp_path, capfd):
    """A wrong CRC in an ancillary chunk and an sRGB chunk of the wrong length are libpng
    warnings: the image still reads, and nothing reaches stderr."""
    px = np.array([[[0], [254]]])
    good = png(px, 0, 8)
    ihdr_end = 8 + 25
    text = chunk(b"tEXt", b"Comment\0made by agronav")
    text = text[:-4] + bytes(4)  # CRC of zeros
    srgb = chunk(b"sRGB", b"\0\0")  # 1 byte long in the standard
    (tmp_path / "m.png").write_bytes(good[:ihdr_end] + text + srgb + good[ihdr_end:])
    capfd.readouterr()
    raw, tri = grids(tmp_path, "m.png", (tmp_path / "m.png").read_bytes())
    assert capfd.readouterr().err == ""
    np.testing.assert_array_equal(tri, [[100, 0]])
