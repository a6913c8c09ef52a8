"""Reading a mask file: a PNG (Pillow, PNG only) or a ``.npy`` array, its content checked
against its extension and its size read from the header and capped before anything is
decoded (:mod:`dualgrasp.io.mask` turns the image into a shape)."""

from __future__ import annotations

import io
import logging
import pickle
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp import config
from dualgrasp.errors import InputError
from dualgrasp.io.files import read_input_bytes

log = logging.getLogger("dualgrasp.io.mask")

Array = NDArray[np.float64]

__all__ = ["read_mask"]


def read_mask(path: str | Path) -> tuple[NDArray[Any], list[str]]:
    """The 2-D array of a mask file, and notes on any conversion.

    ``.npy`` files are loaded without pickles; other files are opened with Pillow. A
    colour image is converted to grey levels; an image whose alpha channel varies uses the
    alpha channel; a multi-frame image its first frame.

    Raises
    ------
    InputError
        Not an image (or not a ``.npy`` array), a damaged or unreadable file.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "text.png"
    >>> _ = f.write_text("not an image")
    >>> read_mask(f)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: .../text.png: not a PNG image (the content does not start like one)
    """
    path = Path(path)
    data = read_input_bytes(path)
    suffix = path.suffix.lower()
    found = _content_kind(data)
    expected = {".npy": "npy", ".png": "PNG"}.get(suffix, "PNG")
    if found != expected:
        # Content and extension must agree: a file is never decoded as something else (a
        # PostScript file named .png would make Pillow run Ghostscript).
        want = "a NumPy .npy array" if expected == "npy" else "a PNG image"
        if found is None:
            raise InputError(f"{path}: not {want} (the content does not start like one)")
        raise InputError(
            f"{path}: a {found} file, but its name says {want} (content and extension must "
            "agree; masks are PNG images or .npy arrays)"
        )
    if expected == "npy":
        return _read_npy(path, data), []
    return _read_png(path, data)


#: Magic bytes of the formats a mask file could be mistaken for (content, not extension).
_MAGIC = (
    (b"\x89PNG\r\n\x1a\n", "PNG"),
    (b"\x93NUMPY", "npy"),
    (b"GIF87a", "GIF"),
    (b"GIF89a", "GIF"),
    (b"II*\x00", "TIFF"),
    (b"MM\x00*", "TIFF"),
    (b"\xff\xd8\xff", "JPEG"),
    (b"BM", "BMP"),
    (b"%!PS", "PostScript"),
    (b"\xc5\xd0\xd3\xc6", "EPS"),
    (b"%PDF", "PDF"),
    (b"RIFF", "RIFF/WebP"),
    (b"\x00\x00\x00\x0cjP", "JPEG 2000"),
)


def _content_kind(data: bytes) -> str | None:
    """The format named by the file's first bytes (None: none of :data:`_MAGIC`)."""
    return next((kind for magic, kind in _MAGIC if data.startswith(magic)), None)


def _check_pixels(path: Path, height: int, width: int) -> None:
    """Refuse an image of more than config.MAX_MASK_PIXELS pixels, before decoding it."""
    if height * width > config.MAX_MASK_PIXELS:
        raise InputError(
            f"{path}: image too large: {width} x {height} = {width * height:,} pixels, more "
            f"than the {config.MAX_MASK_PIXELS:,} a mask may have (~{_MASK_BYTES_PER_PIXEL} bytes "
            f"each to trace: {config.format_bytes(width * height * _MASK_BYTES_PER_PIXEL)}); "
            "downsample it"
        )


#: Peak bytes per pixel of tracing an outline (measured: 12000 x 12000 took 5.3 GB).
_MASK_BYTES_PER_PIXEL = 40


def _read_npy(path: Path, data: bytes) -> NDArray[Any]:
    """A .npy array, its header (shape, dtype) checked before the data are read."""
    fh = io.BytesIO(data)
    try:
        version = np.lib.format.read_magic(fh)
        header = (
            np.lib.format.read_array_header_1_0(fh)
            if version == (1, 0)
            else np.lib.format.read_array_header_2_0(fh)
        )
    except (ValueError, OSError, EOFError) as exc:
        # NumPy's text quotes the header it could not parse: name the failure, not the text
        raise InputError(f"{path}: not a NumPy .npy array (a malformed header: {type(exc).__name__})") from None  # fmt: skip
    shape, _, dtype = header
    if dtype.kind not in "biuf":  # by kind: a structured dtype's str() lists the file's field names
        what = _DTYPE_KINDS.get(dtype.kind, "other")
        raise InputError(
            f"{path}: a .npy mask holds booleans, integers or floats, not {what} values"
        )
    if len(shape) == 3 and shape[2] == 1:
        shape = shape[:2]
    if len(shape) != 2:
        what = f"shape {tuple(shape)}" if len(shape) <= 4 else f"{len(shape)} dimensions"
        raise InputError(f"{path}: a mask is a 2-D array, this one has {what}")
    _check_pixels(path, int(shape[0]), int(shape[1]))
    fh.seek(0)
    try:
        return np.load(fh, allow_pickle=False)
    except (ValueError, OSError, EOFError, pickle.UnpicklingError) as exc:
        raise InputError(f"{path}: not a NumPy .npy array (its data cannot be read: {type(exc).__name__})") from None  # fmt: skip


def _read_png(path: Path, data: bytes) -> tuple[NDArray[Any], list[str]]:
    """A PNG image, decoded by Pillow as PNG only, its size checked from the header first."""
    try:
        from PIL import Image, UnidentifiedImageError
    except ModuleNotFoundError:  # pragma: no cover - a declared dependency
        raise InputError(f"{path}: reading image masks needs Pillow (pip install pillow)") from None
    # Pillow's own bomb check (a warning past 89 Mpx) is off while we open the file: ours,
    # with a far lower cap and the uniform message, runs on the header before load().
    pillow_cap = Image.MAX_IMAGE_PIXELS
    Image.MAX_IMAGE_PIXELS = None
    try:
        # formats=["PNG"]: no other decoder (never Ghostscript's) is even tried. Image.open
        # reads the header only; the size is checked before load() decodes anything.
        with Image.open(io.BytesIO(data), formats=["PNG"]) as img:
            width, height = img.size
            _check_pixels(path, height, width)
            img.load()
            return _image_array(img)
    except InputError:  # our size check (an InputError is a ValueError: not "damaged")
        raise
    except UnidentifiedImageError:
        raise InputError(f"{path}: not an image (Pillow cannot read it as a PNG)") from None
    except Image.DecompressionBombError:  # pragma: no cover - Pillow's cap is off here
        raise InputError(f"{path}: image too large (Pillow refused it as a decompression bomb)") from None  # fmt: skip
    except (OSError, ValueError, SyntaxError) as exc:  # truncated or corrupt data
        # the type, not Pillow's text: it can quote bytes of the file (a chunk's name)
        raise InputError(f"{path}: damaged image (Pillow could not decode it: {type(exc).__name__})") from None  # fmt: skip
    finally:
        Image.MAX_IMAGE_PIXELS = pillow_cap


#: What a .npy dtype's kind is called in a message (its str() could list field names).
_DTYPE_KINDS = {
    "c": "complex",
    "m": "timedelta",
    "M": "datetime",
    "O": "object",
    "S": "byte-string",
    "U": "string",
    "V": "structured (record)",
}


def _image_array(img: Any) -> tuple[NDArray[Any], list[str]]:
    notes: list[str] = []
    if getattr(img, "n_frames", 1) > 1:
        notes.append(f"the image has {img.n_frames} frames: the first was used")
    mode = img.mode
    if mode == "P":
        img = img.convert("RGBA" if "transparency" in img.info else "RGB")
        mode = img.mode
    if mode == "1":
        return np.asarray(img, dtype=bool), notes
    if mode in ("L", "F", "I") or mode.startswith("I;"):
        return np.asarray(img), notes
    if "A" in mode or "a" in mode:
        alpha = np.asarray(img.getchannel("A"))
        if alpha.min() != alpha.max():
            notes.append("the alpha channel was used as the mask (transparent = outside)")
            return alpha, notes
    if mode in ("LA", "La"):
        return np.asarray(img.getchannel("L")), notes
    notes.append(f"the {mode} colour image was converted to grey levels (luma)")
    return np.asarray(img.convert("L")), notes
