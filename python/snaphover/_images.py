"""Decoding texture image files into the arrays the core takes (:func:`read_texture`).

The C++ core reads no image files: ``Ground.from_image(path)``, ``Ground.default()`` and the
scenario setting ``texture=PATH`` call :func:`read_texture` from the bindings and hand its
array to the core. Pillow decodes (it comes with matplotlib, a dependency); OpenCV's image
codecs, which the core used before, brought GDAL and its dozens of libraries into every process.
"""
from __future__ import annotations

import os
import struct
import threading
import zlib
from typing import TYPE_CHECKING, Union

import numpy as np

if TYPE_CHECKING:
    from PIL import Image

__all__ = ["read_texture"]

# The core's largest texture side (kMaxTextureSide in cpp/render/ground.cpp: llvmpipe's largest
# 2D texture); the core checks it again on the decoded array.
_MAX_SIDE = 16384
# Pillow refuses images above 2 * Image.MAX_IMAGE_PIXELS (179 M pixels by default) and warns
# above it (89 M): textures up to 16384 x 16384 (268 M) are valid here, and their sides are
# checked before decoding, so the limit is raised to that size while a texture is decoded (a
# module global of Pillow's: under a lock, and put back after; another thread opening an image
# meanwhile sees the raised limit). Larger than twice that, Pillow's refusal is the cause of
# "could not read an image".
_MAX_PIXELS = _MAX_SIDE * _MAX_SIDE
_pillow_limit = threading.Lock()

# Pillow's 16-bit gray modes (native, little- and big-endian samples).
_GRAY16_MODES = ("I;16", "I;16L", "I;16B", "I;16N")
# What decoding a damaged or truncated file raises (Pillow's decoders, its PNG chunk reader).
_DECODE_ERRORS = (OSError, SyntaxError, EOFError, ValueError, IndexError, struct.error, zlib.error)


def _error(path: str) -> ValueError:
    return ValueError(f"could not read an image from path {path!r}")


def read_texture(path: Union[str, "os.PathLike[str]"]) -> np.ndarray:
    """Decode an image file into a texture: uint8 (H, W) gray or (H, W, 3) RGB.

    Any format Pillow reads (PNG, JPEG, TIFF, BMP, WebP, PNM, GIF, ...); of a file with several
    frames, the first. Gray stays gray (1-, 2- and 4-bit gray scaled to 0-255); colour becomes
    RGB, a palette is expanded and alpha is dropped (not composited). 16-bit samples keep their
    high byte (``v >> 8``, libpng's and OpenCV's conversion to 8 bits), except in a 16-bit
    colour PNM, which Pillow itself brings to 8 bits as ``round(v * 255 / 65535)`` (at most 1
    apart). A CMYK JPEG is converted as OpenCV's imread did (``k - ((255 - c) k >> 8)`` per
    channel on the stored inverted samples). EXIF orientation is not applied: row 0 is the
    file's first row.

    Parameters
    ----------
    path : str or os.PathLike
        The image file.

    Returns
    -------
    numpy.ndarray
        uint8, C-contiguous, (H, W) or (H, W, 3).

    Raises
    ------
    ValueError
        ``could not read an image from path '...'`` for a missing, unreadable, truncated or
        undecodable file (the reason is the exception's ``__cause__``); a message naming the
        pixel type for samples that are neither 8- nor 16-bit integers (float images, 32-bit
        integers beyond 16 bits) or another colour model; ``texture sides must be at most
        16384`` for a larger image, before it is decoded.
    """
    from PIL import Image

    path = os.fspath(path)
    with _pillow_limit:
        saved = Image.MAX_IMAGE_PIXELS
        if saved is not None:
            Image.MAX_IMAGE_PIXELS = max(saved, _MAX_PIXELS)
        try:
            try:
                image = Image.open(path)
            except (OSError, ValueError, SyntaxError, Image.DecompressionBombError) as exc:
                # Missing, a folder, unreadable or not an image (UnidentifiedImageError is an OSError).
                raise _error(path) from exc
            with image:
                width, height = image.size
                if width > _MAX_SIDE or height > _MAX_SIDE:
                    raise ValueError(f"texture sides must be at most {_MAX_SIDE}, got {height} x {width}")
                try:
                    image.load()
                except (*_DECODE_ERRORS, Image.DecompressionBombError) as exc:
                    raise _error(path) from exc
                return _texels(image, path)
        finally:
            Image.MAX_IMAGE_PIXELS = saved


def _texels(image: "Image.Image", path: str) -> np.ndarray:
    mode, fmt = image.mode, image.format
    if mode in ("L", "RGB"):
        texels = np.asarray(image)
    elif mode in ("RGBA", "RGBX"):
        texels = np.asarray(image)[..., :3]
    elif mode == "1":
        texels = np.asarray(image.convert("L"))
    elif mode in _GRAY16_MODES:
        texels = (np.asarray(image).astype(np.uint16) >> 8).astype(np.uint8)
    elif mode == "I":
        # 32-bit integers: what older Pillow versions made of 16-bit gray PNG files.
        wide = np.asarray(image)
        if wide.size and (wide.min() < 0 or wide.max() > 0xFFFF):
            raise ValueError(f"texture file {path!r} must have 8- or 16-bit samples, got 32-bit integers "
                             f"from {int(wide.min())} to {int(wide.max())}")
        texels = (wide.astype(np.uint32) >> 8).astype(np.uint8)
    elif mode == "CMYK" and fmt in ("JPEG", "MPO"):
        # libjpeg's samples (Adobe's inverted CMYK, which Pillow inverts back) through OpenCV's
        # CMYK-to-BGR of its JPEG decoder, so that such a texture keeps its former texels.
        stored = 255 - np.asarray(image).astype(np.int32)
        k = stored[..., 3:]
        texels = (k - (((255 - stored[..., :3]) * k) >> 8)).astype(np.uint8)
    elif mode in ("P", "PA"):
        # The palette's colours, through RGBA: converting a palette with transparency to RGB
        # makes Pillow warn. Alpha is then dropped.
        texels = np.asarray(image.convert("RGBA"))[..., :3]
    elif mode in ("LA", "CMYK", "YCbCr"):
        texels = np.asarray(image.convert("RGB"))
    else:
        raise ValueError(f"texture file {path!r} must be 8- or 16-bit gray, RGB or RGBA (or a palette, "
                         f"CMYK, YCbCr), got Pillow mode {mode!r}")
    return np.ascontiguousarray(texels, dtype=np.uint8)
