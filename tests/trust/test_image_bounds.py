"""Every number of an image file is bounded where it is read (issue 25): a PNG header's
width, height, bit depth and colour type, and every sample of an image that is not 8-bit
(16-bit, 32-bit integer, floating-point: NaN, infinity, 3e38, -1, 65535), give one line
naming the file, the field and the value, exit 2 through ``evbots vision decode``, and
nothing is written (docs/vision.md)."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.vision.decode import VisionError, load_image

SETTINGS = settings(max_examples=30, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
SIZE = (160, 120)  # width, height
runner = CliRunner()


def _png(width: int, height: int, depth: int = 8, colour: int = 2) -> bytes:
    """A PNG file with this ``IHDR`` (valid CRCs) and an empty image stream."""
    def chunk(kind: bytes, body: bytes) -> bytes:
        return (struct.pack(">I", len(body)) + kind + body
                + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))

    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
            + chunk(b"IDAT", zlib.compress(b"")) + chunk(b"IEND", b""))


def _refused_by_the_command_line(tmp_path, path) -> str:
    """``evbots vision decode PATH --png OUT`` (OUT existing): one line, exit 2, OUT kept."""
    out = tmp_path / "fig.png"
    out.write_bytes(b"the user's figure")
    res = runner.invoke(app, ["vision", "decode", str(path), "--png", str(out)])
    assert res.exit_code == 2 and isinstance(res.exception, SystemExit), res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}: "), res.output
    assert out.read_bytes() == b"the user's figure"
    return lines[0]


def _one_line(path) -> str:
    with pytest.raises(VisionError) as info:
        load_image(path)
    line = str(info.value)
    assert "\n" not in line and line.startswith(f"{path}: ")
    return line


@SETTINGS
@given(width=st.integers(0, 2**32 - 1), height=st.integers(0, 2**32 - 1))
def test_any_png_width_and_height_but_160_x_120_are_named(tmp_path, width, height):
    if (width, height) == SIZE:
        height += 1
    path = tmp_path / "size.png"
    path.write_bytes(_png(width, height))
    assert _one_line(path).endswith(f"expected 160 x 120 pixels (width x height), got "
                                    f"{width} x {height} (PNG header)")


VALID_PNG = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}


@SETTINGS
@given(depth=st.integers(0, 255), colour=st.integers(0, 255))
def test_a_png_bit_depth_and_colour_type_that_png_has_not_are_named(tmp_path, depth, colour):
    path = tmp_path / "depth.png"
    path.write_bytes(_png(*SIZE, depth, colour))
    line = _one_line(path)
    if depth in VALID_PNG.get(colour, ()):  # valid header: the empty stream is the fault
        assert "PNG header" not in line
    else:
        assert line.endswith(f"PNG header: bit depth {depth} with colour type {colour} is "
                             "not a valid PNG combination")


def _image_with(mode: str, dtype, value, x: int, y: int) -> Image.Image:
    """A 160 x 120 one-channel image of Pillow ``mode``: 0 but ``value`` at (x, y)."""
    a = np.zeros(SIZE[::-1], dtype=dtype)
    a[y, x] = value
    im = Image.fromarray(a)
    assert im.mode == mode
    return im


OUT_OF_RANGE_FLOATS = st.floats(width=32).filter(lambda v: not 0 <= v <= 255)
PIXELS = st.tuples(st.integers(0, SIZE[0] - 1), st.integers(0, SIZE[1] - 1))


@SETTINGS
@given(value=OUT_OF_RANGE_FLOATS, pixel=PIXELS)
def test_a_float_sample_outside_0_255_is_named_with_its_pixel(tmp_path, value, pixel):
    x, y = pixel
    path = tmp_path / "float.tiff"
    _image_with("F", np.float32, value, x, y).save(path)
    line = _one_line(path)
    assert line == (f"{path}: pixel (x {x}, y {y}) is {float(np.float32(value)):.7g}: the "
                    "samples of a 32-bit floating-point image (mode F) must be numbers in "
                    "0..255 (docs/vision.md)")


@SETTINGS
@given(
    case=st.one_of(
        st.tuples(st.just("I;16"), st.integers(256, 2**16 - 1)),
        st.tuples(st.just("I"), st.one_of(st.integers(-(2**31), -1),
                                          st.integers(256, 2**31 - 1))),
    ),
    pixel=PIXELS,
)
def test_an_integer_sample_outside_0_255_is_named_with_its_pixel(tmp_path, case, pixel):
    mode, value = case
    x, y = pixel
    path = tmp_path / ("i16.png" if mode == "I;16" else "i32.tiff")
    _image_with(mode, np.uint16 if mode == "I;16" else np.int32, value, x, y).save(path)
    with Image.open(path) as im:
        assert im.mode == mode  # as saved
    words = "16-bit" if mode == "I;16" else "32-bit integer"
    assert _one_line(path) == (f"{path}: pixel (x {x}, y {y}) is {value}: the samples of a "
                               f"{words} image (mode {mode}) must be numbers in 0..255 "
                               "(docs/vision.md)")


@SETTINGS
@given(value=st.floats(0, 255, width=32), pixel=PIXELS)
def test_float_samples_inside_0_255_are_read(tmp_path, value, pixel):
    x, y = pixel
    path = tmp_path / "float.tiff"
    _image_with("F", np.float32, value, x, y).save(path)
    a = load_image(path)
    assert a.shape == (120, 160, 3) and a.dtype == np.uint8


@pytest.mark.parametrize("case", ["nan", "65535", "width", "depth"])
def test_bad_image_numbers_are_one_line_exit_2_on_the_command_line(tmp_path, case):
    path = tmp_path / ("bad.tiff" if case == "nan" else "bad.png")
    if case == "nan":
        _image_with("F", np.float32, np.nan, 3, 4).save(path)
        field = "pixel (x 3, y 4) is nan"
    elif case == "65535":
        _image_with("I;16", np.uint16, 65535, 0, 0).save(path)
        field = "pixel (x 0, y 0) is 65535"
    elif case == "width":
        path.write_bytes(_png(2**31, 120))
        field = f"got {2**31} x 120 (PNG header)"
    else:
        path.write_bytes(_png(*SIZE, 9, 2))
        field = "bit depth 9 with colour type 2"
    assert field in _refused_by_the_command_line(tmp_path, path)
