"""Texture image files: Ground.from_image(path), Ground.default() and the scenario setting
``texture=PATH`` decode in Python (snaphover/_images.py, Pillow), not through OpenCV's image
codecs in the core. The files are written here with Pillow (or a few lines of PNG for what
Pillow cannot write) and the textures compared with the arrays written; JPEG, being lossy, also
with OpenCV's imread (what the core used), where the test extras have it."""
import hashlib
import os
import re
import struct
import subprocess
import sys
import warnings
import zlib

import numpy as np
import pytest
from PIL import Image

import snaphover as sh
from snaphover import scenarios

RNG = np.random.default_rng(11)
GRAY = RNG.integers(0, 256, (23, 41), dtype=np.uint8)
COLOUR = RNG.integers(0, 256, (23, 41, 3), dtype=np.uint8)


def _texture(path):
    return np.asarray(sh.Ground.from_image(path).texture)


def _png(path, samples, colour_type):
    """A 16-bit PNG written by hand (Pillow writes no 16-bit colour): samples (H, W[, C]) uint16."""
    h, w = samples.shape[:2]
    rows = b"".join(b"\0" + row.astype(">u2").tobytes() for row in samples)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, colour_type, 0, 0, 0))
                     + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


# ----- What a file gives ---------------------------------------------------------------------

def test_png_gray_colour_alpha_and_palette(tmp_path):
    """Gray stays gray, colour stays RGB (in that order), alpha is dropped without compositing,
    gray with alpha becomes RGB, a palette gives its colours, 1-bit gray gives 0 and 255.
    Catches a decoder that composites alpha, swaps to BGR or keeps a palette's indices."""
    alpha = RNG.integers(0, 256, GRAY.shape, dtype=np.uint8)
    Image.fromarray(GRAY).save(tmp_path / "gray.png")
    Image.fromarray(COLOUR).save(tmp_path / "rgb.png")
    Image.fromarray(np.dstack([COLOUR, alpha])).save(tmp_path / "rgba.png")
    Image.fromarray(np.dstack([GRAY, alpha]), "LA").save(tmp_path / "la.png")
    palette = RNG.integers(0, 256, (256, 3), dtype=np.uint8)
    indexed = Image.fromarray(GRAY, "P")
    indexed.putpalette(palette.tobytes())
    indexed.info["transparency"] = bytes(range(256))  # per-index alpha: dropped as well
    indexed.save(tmp_path / "palette.png")
    Image.fromarray(GRAY > 127).save(tmp_path / "bits.png")

    np.testing.assert_array_equal(_texture(tmp_path / "gray.png"), GRAY)
    np.testing.assert_array_equal(_texture(str(tmp_path / "gray.png")), GRAY)  # str or os.PathLike
    np.testing.assert_array_equal(_texture(tmp_path / "rgb.png"), COLOUR)
    np.testing.assert_array_equal(_texture(tmp_path / "rgba.png"), COLOUR)
    np.testing.assert_array_equal(_texture(tmp_path / "la.png"), np.dstack([GRAY] * 3))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning about the palette's transparency either
        np.testing.assert_array_equal(_texture(tmp_path / "palette.png"), palette[GRAY])
    np.testing.assert_array_equal(_texture(tmp_path / "bits.png"), np.where(GRAY > 127, 255, 0))


def test_sixteen_bit_samples_keep_their_high_byte(tmp_path):
    """16-bit gray (PNG, TIFF) and colour (PNG, RGB and RGBA) become 8-bit by v >> 8, the same
    rule for every kind of file (libpng's and OpenCV's reduction to 8 bits). The C++ reader
    refused 16-bit files. Catches a clip to 255 (Pillow's own I;16 -> L), a rounding or a
    scaling by the image's range, and gray and colour files treated differently."""
    edges = np.array([0, 0xFF, 0x100, 0x7FFF, 0x8000, 0xFEFF, 0xFF00, 0xFFFF], np.uint16)
    gray16 = np.concatenate([np.tile(edges, (23, 1)), RNG.integers(0, 65536, (23, 33), dtype=np.uint16)], axis=1)
    expected = (gray16 // 256).astype(np.uint8)
    assert list(expected[0, :8]) == [0, 0, 1, 127, 128, 254, 255, 255]
    Image.fromarray(gray16).save(tmp_path / "gray16.png")
    Image.fromarray(gray16).save(tmp_path / "gray16.tif")
    assert Image.open(tmp_path / "gray16.png").mode.startswith("I")  # really a 16-bit file
    np.testing.assert_array_equal(_texture(tmp_path / "gray16.png"), expected)
    np.testing.assert_array_equal(_texture(tmp_path / "gray16.tif"), expected)

    rgb16 = RNG.integers(0, 65536, (23, 41, 3), dtype=np.uint16)
    rgb16[0, :8, 1] = edges
    _png(tmp_path / "rgb16.png", rgb16, colour_type=2)
    np.testing.assert_array_equal(_texture(tmp_path / "rgb16.png"), (rgb16 // 256).astype(np.uint8))
    rgba16 = RNG.integers(0, 65536, (23, 41, 4), dtype=np.uint16)
    _png(tmp_path / "rgba16.png", rgba16, colour_type=6)
    np.testing.assert_array_equal(_texture(tmp_path / "rgba16.png"), (rgba16[..., :3] // 256).astype(np.uint8))

    # 32-bit integer samples within 16 bits (older Pillow versions read 16-bit PNG so) follow
    # the same rule; beyond 16 bits they are refused.
    Image.fromarray(gray16.astype(np.int32)).save(tmp_path / "int32.tif")
    np.testing.assert_array_equal(_texture(tmp_path / "int32.tif"), expected)
    Image.fromarray(gray16.astype(np.int32) * 2).save(tmp_path / "int32_wide.tif")
    with pytest.raises(ValueError, match="8- or 16-bit samples, got 32-bit integers from 0 to 131070"):
        _texture(tmp_path / "int32_wide.tif")


JPEGS = pytest.mark.parametrize("name, options", [
    ("gray.jpg", {"quality": 90}),
    ("rgb420.jpg", {"quality": 85}),                       # chroma halved both ways (the default)
    ("rgb444.jpg", {"quality": 95, "subsampling": 0}),
    ("progressive.jpg", {"quality": 80, "progressive": True}),
    ("cmyk.jpg", {"quality": 90}),                         # Adobe's inverted CMYK
    ("rotated.jpg", {"quality": 90, "orientation": 6}),    # EXIF orientation: not applied
])


def _jpeg(tmp_path, name, options):
    """A smooth image written as the JPEG ``name``: (its path, the array written)."""
    yy, xx = np.mgrid[0:96, 0:136]
    smooth = np.dstack([(xx * 1.8) % 256, (yy * 2.6) % 256, (xx + yy) % 256]).astype(np.uint8)
    written = smooth[..., 0] if name.startswith("gray") else smooth
    options = dict(options)
    image = Image.fromarray(written)
    if name.startswith("cmyk"):
        image = image.convert("CMYK")
    if "orientation" in options:
        exif = image.getexif()
        exif[0x0112] = options.pop("orientation")
        options["exif"] = exif.tobytes()
    image.save(tmp_path / name, **options)
    return tmp_path / name, written


@JPEGS
def test_jpeg_is_the_image_written_up_to_its_loss(tmp_path, name, options):
    """Gray stays gray, colour is RGB, the rotated file keeps its stored rows. Catches an
    applied EXIF rotation (a 136 x 96 texture), BGR order, CMYK left undone."""
    path, written = _jpeg(tmp_path, name, options)
    texture = _texture(path)
    assert texture.shape == written.shape
    assert np.median(np.abs(texture.astype(int) - written)) <= 3


@JPEGS
def test_jpeg_texels_are_the_former_ones(tmp_path, name, options):
    """A JPEG gives the texels OpenCV's imread (IMREAD_UNCHANGED, then BGR to RGB) gave, what
    the core used (the same IDCT and chroma upsampling of libjpeg-turbo, OpenCV's CMYK
    conversion), so textures from JPEG files render as before. Catches another IDCT or
    upsampling, and Pillow's own CMYK to RGB (1 level off)."""
    cv2 = pytest.importorskip("cv2")
    path, _ = _jpeg(tmp_path, name, options)
    former = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if former.ndim == 3:
        former = cv2.cvtColor(former, cv2.COLOR_BGR2RGB)
    np.testing.assert_array_equal(_texture(path), former)


def test_the_default_ground_keeps_its_texels():
    """The shipped grass (8-bit gray PNG, lossless: any correct decoder gives these bytes) is
    the texture the OpenCV reader made of it, byte for byte (digest taken from that build), so
    every render of the default ground is unchanged; the scenarios' default texture is it too.
    Catches a gamma or colour conversion, or the photograph read as RGB."""
    texture = np.asarray(sh.Ground.default().texture)
    assert texture.shape == (512, 512) and texture.dtype == np.uint8
    digest = hashlib.sha256(np.ascontiguousarray(texture).tobytes()).hexdigest()
    assert digest == "b18dae4c68bf850a7a7b28a29d1846c76be890665117b57fd125fe29c4d4ede6"
    np.testing.assert_array_equal(scenarios.snapshot_2d(duration=0.1).build().config.texture, texture)


def test_scenario_texture_setting_reads_files(tmp_path):
    Image.fromarray(COLOUR).save(tmp_path / "field.png")
    scenario = scenarios.snapshot_2d(duration=0.1)
    scenario.set("texture", str(tmp_path / "field.png"))
    np.testing.assert_array_equal(scenario.config.texture, COLOUR)
    assert scenario.texture_source == str(tmp_path / "field.png")


# ----- Errors --------------------------------------------------------------------------------

def _garbage(path):
    path.write_bytes(RNG.integers(0, 256, 3000, dtype=np.uint8).tobytes())


def _text(path):
    path.write_text("not an image\n")


def _empty(path):
    path.write_bytes(b"")


def _folder(path):
    path.mkdir()


def _truncated_png(path):
    Image.fromarray(COLOUR).save(path)
    path.write_bytes(path.read_bytes()[:-2000])


def _corrupt_png(path):
    Image.fromarray(GRAY).save(path)
    data = bytearray(path.read_bytes())
    data[-30] ^= 0xFF  # inside the compressed pixels
    path.write_bytes(bytes(data))


def _truncated_jpeg(path):
    Image.fromarray(COLOUR).resize((400, 300)).save(path, quality=90)
    path.write_bytes(path.read_bytes()[:3000])


@pytest.mark.parametrize("make", [None, _garbage, _text, _empty, _folder, _truncated_png, _corrupt_png,
                                  _truncated_jpeg])
def test_missing_or_unreadable_files_raise_the_former_error(tmp_path, make):
    """The message and type of the C++ reader (ValueError: could not read an image from path
    '...'), for a missing file and for every kind of unreadable one; Pillow's reason is the
    cause. A truncated JPEG is refused as well (OpenCV's reader filled its missing rows with
    gray and went on). Catches Pillow's own exceptions (FileNotFoundError, OSError,
    UnidentifiedImageError) leaking out, and a half-decoded image accepted."""
    path = tmp_path / ("missing.png" if make is None else f"{make.__name__[1:]}.png")
    if make is not None:
        make(path)
    with pytest.raises(ValueError, match=f"^could not read an image from path {re.escape(repr(str(path)))}$") as info:
        sh.Ground.from_image(path)
    assert info.value.__cause__ is not None
    if make not in (None, _folder):  # (those: "texture file '...' does not exist", test_sim_truth.py)
        with pytest.raises(ValueError, match="could not read an image from path"):
            scenarios.snapshot_2d(duration=0.1).set("texture", str(path))


def test_other_pixel_types_and_oversized_files_are_refused(tmp_path):
    Image.fromarray(RNG.random((8, 8)).astype(np.float32)).save(tmp_path / "float.tif")
    with pytest.raises(ValueError, match="must be 8- or 16-bit gray, RGB or RGBA .* got Pillow mode 'F'"):
        sh.Ground.from_image(tmp_path / "float.tif")
    # The core's limit, in its words, checked before the image is decoded.
    Image.fromarray(np.zeros((3, 16385), np.uint8)).save(tmp_path / "wide.png")
    with pytest.raises(ValueError, match=r"^texture sides must be at most 16384, got 3 x 16385$"):
        sh.Ground.from_image(tmp_path / "wide.png")


def test_pillow_pixel_limit_does_not_refuse_large_textures(tmp_path, monkeypatch):
    """Textures up to 16384 x 16384 are valid, above Pillow's decompression-bomb limit (179 M
    pixels, a warning above 89 M): the reader raises that limit while it decodes and puts it
    back. Here the limit is made tiny instead of the file huge. Catches DecompressionBombError
    or its warning for a valid texture, and a limit left changed."""
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 100)
    Image.fromarray(GRAY).save(tmp_path / "gray.png")  # 943 pixels: 9 times that limit
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_array_equal(_texture(tmp_path / "gray.png"), GRAY)
    assert Image.MAX_IMAGE_PIXELS == 100


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/maps")
def test_reading_a_texture_loads_no_opencv_codecs_or_gdal():
    """The core no longer links OpenCV's imgcodecs, which brought libgdal (and its dozens of
    libraries: libpoppler, libnetcdf, libhdf5, ...) into every process that imported snaphover."""
    code = "import snaphover as sh; sh.Ground.default(); print(open('/proc/self/maps').read())"
    maps = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                          env=dict(os.environ), timeout=120).stdout
    assert "_core" in maps
    for library in ("libgdal", "libopencv_imgcodecs"):
        assert library not in maps
