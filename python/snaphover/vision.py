"""Srinivasan's Image Interpolation Algorithm (I2A): optic flow, snapshot displacement, loom.

Sign convention (:ref:`model-frames`, :ref:`model-i2a`): a displacement ``(dx, dy)`` is the
motion of image content from the reference image to the current image, ``+dx`` = columns to
the right, ``+dy`` = rows down, in pixels. Images are 2-D ``uint8`` or floating-point arrays
(row-major, origin top-left).

Two modes share one engine (``cpp/vision/``):

* :meth:`~snaphover.vision.I2A.paper` - the paper's snapshot settings (32 x 32 boxcar prefilter, 128 x 128
  patch, reference shift D = 32 px, 16 x 16 grid of vectors averaged), a single step. It is
  biased: on a sinusoid of wavenumber k a shift s reads ``D sin(k s) / sin(k D)``.
* :meth:`~snaphover.vision.I2A.accurate` - the same prefilter, registered coarse to fine (integer search on a
  2x2-block pyramid, then Gauss-Newton iterations that warp the current image by the estimate
  and re-solve the residual with a +-1 px reference shift over the whole overlap).

Examples
--------
A known shift of a test texture (:mod:`snaphover.testing`), measured frame to frame and
against a snapshot:

>>> import snaphover as sh
>>> from snaphover import testing
>>> texture = testing.procedural_texture("pink", size=512, seed=1)
>>> reference = testing.fourier_shift(texture, 0.0, 0.0)
>>> current = testing.fourier_shift(texture, 3.25, -1.5)
>>> i2a = sh.I2A.accurate()
>>> dx, dy = i2a.translation(reference, current)
>>> abs(dx - 3.25) < 0.05 and abs(dy + 1.5) < 0.05
True
>>> snap = sh.Snapshot(i2a)
>>> snap.capture(reference)
>>> shift = snap.displacement(current)
>>> shift.valid, abs(shift.dx - 3.25) < 0.05
(True, True)
"""
from __future__ import annotations

import math
import warnings
from typing import Any, Callable, Optional, Sequence, Tuple, Union, cast

import numpy as np
import numpy.typing as npt

from . import _checks, _core

PreparedImage = _core.PreparedImage
FlowField = _core.FlowField
Similarity = _core.Similarity
LockParams = _core.LockParams
LockState = _core.LockState
SnapshotMatch = _core.SnapshotMatch
I2AParams = _core.I2AParams

ImageLike = Union[np.ndarray, "_core.PreparedImage"]
#: What the unit conversions return: a float for a scalar input (a NumPy scalar), else an array.
FloatOrArray = Union[float, np.ndarray]

__all__ = [
    "I2A",
    "I2A_FIELDS",
    "I2AParams",
    "Translation",
    "Snapshot",
    "FlowField",
    "PreparedImage",
    "Similarity",
    "attitude_shift_px",
    "LockParams",
    "LockState",
    "SnapshotMatch",
    "registration_correlation",
    "loom",
    "scale_change",
    "height_ratio",
    "px_to_rad",
    "rad_to_m",
    "px_to_m",
    "flow_px_to_rad_s",
    "image_to_body",
    "image_to_ned",
    "mean_flow",
]


class Translation(Tuple[float, float]):
    """``(dx, dy)`` in pixels that also carries ``valid`` and ``iterations``.

    Unpacks like a plain pair: ``dx, dy = i2a.translation(a, b)``. An invalid estimate
    (a textureless image, no overlap) is ``(nan, nan)`` with ``valid = False``.

    Parameters
    ----------
    dx, dy : float
        Content displacement, +columns and +rows, px.
    valid : bool, default True
        Whether the registration succeeded.
    iterations : int, default 0
        Gauss-Newton iterations summed over the levels (0 in paper mode).

    Attributes
    ----------
    valid : bool
    iterations : int
    """

    valid: bool
    iterations: int

    def __new__(cls, dx: float, dy: float, valid: bool = True, iterations: int = 0) -> "Translation":
        obj = super().__new__(cls, (float(dx), float(dy)))
        obj.valid = bool(valid)
        obj.iterations = int(iterations)
        return obj

    @property
    def dx(self) -> float:
        """Content displacement, +columns, px."""
        return self[0]

    @property
    def dy(self) -> float:
        """Content displacement, +rows, px."""
        return self[1]

    def __getnewargs__(self) -> Tuple[float, float, bool, int]:  # pickle and copy keep valid and iterations
        return (self[0], self[1], self.valid, self.iterations)

    def __repr__(self) -> str:
        return f"Translation(dx={self[0]:.4f}, dy={self[1]:.4f}, valid={self.valid})"


def _check_image(image: np.ndarray, name: str) -> np.ndarray:
    array = np.asarray(image)
    if array.ndim != 2:
        raise ValueError(f"{name} must be a 2-D array (rows, cols), got shape {array.shape}")
    if array.dtype != np.uint8 and array.dtype.kind != "f":
        raise ValueError(f"{name} dtype must be uint8 or floating point, got {array.dtype}")
    if array.size == 0:
        raise ValueError(f"{name} is empty (shape {array.shape})")
    return array


def _guess(guess: Optional[Sequence[float]]) -> np.ndarray:
    if guess is None:
        return np.zeros(2)
    g = np.asarray(guess, dtype=float)
    if g.shape != (2,):
        raise ValueError(f"guess must be (dx, dy), got shape {g.shape}")
    return g


#: The I2A's settings, in order: the C++ struct's own list (``I2AParams::for_each_field``),
#: whose defaults (cpp/vision/i2a.hpp) are the one home of every I2A number.
I2A_FIELDS: Tuple[str, ...] = tuple(_core.I2AParams.fields())


def _i2a_setting(name: str, value: Any, current: Any) -> Any:
    """``value`` checked as the I2AParams field ``name`` whose present value is ``current``."""
    if isinstance(current, _core.I2AMode):
        if isinstance(value, _core.I2AMode):
            return value
        if isinstance(value, str) and value in _core.I2AMode.__members__:
            return _core.I2AMode.__members__[value]
        raise ValueError(f"mode must be one of {sorted(_core.I2AMode.__members__)}, got {value!r}")
    if isinstance(current, int):
        return _checks.integer(name, value)
    return _checks.number(name, value)


class I2A:
    """Srinivasan's Image Interpolation Algorithm with its settings (:ref:`model-i2a`).

    The settings of ``params`` (default: the paper's), with any field of
    :class:`~snaphover.I2AParams` changed by name (:data:`~snaphover.vision.I2A_FIELDS`, each documented on
    :class:`~snaphover.I2AParams`). ``iterate=`` (the old name of ``mode``) warns and still
    works for one release.

    Parameters
    ----------
    params : snaphover.I2AParams, optional
        The starting settings (default: :meth:`paper`'s).
    **settings
        Fields of :class:`~snaphover.I2AParams` by name. The main ones:
        ``prefilter`` (boxcar width N, px; the paper uses 32), ``patch`` (box window width P of
        the per-pixel solve, px; 128), ``shift`` (reference shift D, px; 32), ``grid`` (the
        flow field is sampled on a grid x grid of patch centres; 16) and ``mode``
        (``"paper"``, the single step, or ``"accurate"``, coarse-to-fine registration;
        :meth:`accurate` also sets ``row_stride`` 4 and ``fine_prefilter`` 8).

    Raises
    ------
    TypeError
        For an unknown setting.
    ValueError
        For a bad value, naming the setting.

    Examples
    --------
    >>> import snaphover as sh
    >>> sh.I2A.paper()
    I2A(prefilter=32, patch=128, shift=32, grid=16, single step)
    >>> sh.I2A.accurate(grid=8).params.grid
    8
    """

    def __init__(self, params: Optional[_core.I2AParams] = None, **settings: Any) -> None:
        p = _core.I2AParams()
        if params is not None:
            for name in I2A_FIELDS:
                setattr(p, name, getattr(params, name))
        if "iterate" in settings:
            if "mode" in settings:
                raise TypeError("I2A: give mode, not both it and its deprecated name iterate")
            warnings.warn("I2A(iterate=) is deprecated: use mode='accurate' or mode='paper'", DeprecationWarning,
                          stacklevel=2)
            settings["mode"] = "accurate" if settings.pop("iterate") else "paper"
        for name, value in settings.items():
            if name not in I2A_FIELDS:
                raise TypeError(f"I2A got an unexpected setting {name!r}; the settings are {I2A_FIELDS}")
            setattr(p, name, _i2a_setting(name, value, getattr(p, name)))
        self._core = _core.I2ACore(p)  # validates: ValueError names the bad setting

    @classmethod
    def paper(cls, **overrides: Any) -> "I2A":
        """Exactly the paper's snapshot settings, single step, with ``overrides`` by name."""
        return cls(_core.I2AParams.paper(), **overrides)

    @classmethod
    def accurate(cls, **overrides: Any) -> "I2A":
        """The paper's prefilter and grid with coarse-to-fine iterative registration, with
        ``overrides`` by name."""
        return cls(_core.I2AParams.accurate(), **overrides)

    @property
    def params(self) -> "_core.I2AParams":
        """The settings, a :class:`~snaphover.I2AParams`."""
        return self._core.params

    @property
    def core(self) -> "_core.I2ACore":
        """The C++ engine (for the closed loop and benchmarks)."""
        return self._core

    def __repr__(self) -> str:
        p = self.params
        mode = "accurate" if p.mode == _core.I2AMode.accurate else "single step"
        return (f"I2A(prefilter={p.prefilter}, patch={p.patch}, shift={p.shift}, grid={p.grid}, "
                f"{mode})")

    def prepare(self, image: ImageLike, name: str = "image") -> PreparedImage:
        """Prefilter an image once; the result can be reused as reference and current.

        Parameters
        ----------
        image : numpy.ndarray or snaphover.PreparedImage
            2-D uint8 or floating-point (rows, cols); a PreparedImage is returned as it is.
        name : str, default "image"
            What error messages call it.

        Returns
        -------
        snaphover.PreparedImage

        Raises
        ------
        ValueError
            For an array that is not 2-D, of another dtype, or empty.
        """
        if isinstance(image, _core.PreparedImage):
            return image
        return self._core.prepare(_check_image(image, name))

    def _pair(self, reference: ImageLike, current: ImageLike) -> Tuple[PreparedImage, PreparedImage]:
        ref = self.prepare(reference, "reference")
        cur = self.prepare(current, "current")
        if ref.shape != cur.shape:
            raise ValueError(
                f"reference and current images differ in shape: {ref.shape} vs {cur.shape}")
        return ref, cur

    def translation(self, reference: ImageLike, current: ImageLike,
                    guess: Optional[Sequence[float]] = None) -> Translation:
        """Mean content displacement ``(dx, dy)`` in px from ``reference`` to ``current``.

        Parameters
        ----------
        reference, current : numpy.ndarray or snaphover.PreparedImage
            Images of one shape (see :meth:`prepare`).
        guess : sequence of float, optional
            (dx, dy) in px (accurate mode): centres the coarse search and starts the
            iterations, e.g. the previous frame's estimate when tracking.

        Returns
        -------
        Translation
            NaN with ``valid`` False for a textureless pair or no overlap.

        Raises
        ------
        ValueError
            For bad images, images of different shapes, or a guess that is not 2 numbers.
        """
        ref, cur = self._pair(reference, current)
        t = self._core.translation(ref, cur, _guess(guess))
        return Translation(t.dx, t.dy, t.valid, t.iterations)

    def flow_field(self, reference: ImageLike, current: ImageLike, dense: bool = False,
                   guess: Optional[Sequence[float]] = None, level: int = 0) -> FlowField:
        """Optic flow on the grid x grid patch centres.

        Parameters
        ----------
        reference, current : numpy.ndarray or snaphover.PreparedImage
            Images of one shape.
        dense : bool, default False
            The per-pixel solve at every pixel whose patch fits (arrays of that size) instead
            of the grid.
        guess : sequence of float, optional
            As for :meth:`translation` (the accurate mode's global fit starts from it).
        level : int, default 0
            Accurate mode: the pyramid level the field is computed at (vectors still in
            source px); 0 in paper mode.

        Returns
        -------
        snaphover.FlowField
            ``u``, ``v`` (px, NaN where invalid), ``valid``, ``x``, ``y`` (patch centres,
            image coordinates with pixel (r, c) centred at (c + 0.5, r + 0.5)).
        """
        ref, cur = self._pair(reference, current)
        return self._core.flow_field(ref, cur, bool(dense), _guess(guess), int(level))


    def similarity(self, reference: ImageLike, current: ImageLike,
                   guess: Union[None, Sequence[float], Similarity] = None) -> Similarity:
        """Global similarity (translation, scale change, rotation) of ``current`` against
        ``reference``; in accurate mode much cheaper than :meth:`flow_field` (no per-patch
        residual).

        Parameters
        ----------
        reference, current : numpy.ndarray or snaphover.PreparedImage
            Images of one shape.
        guess : sequence of float or snaphover.Similarity, optional
            ``(dx, dy)`` (px) to start the translation from, or, when tracking a sequence,
            the previous frame's Similarity: accurate mode then starts from its scale and
            rotation too and follows scale changes far beyond the ~12 % a cold start captures
            (an invalid one is ignored).

        Returns
        -------
        snaphover.Similarity
            ``dx, dy`` (translation of the image centre, px), ``scale`` (the scale change s,
            magnification - 1; ``-scale`` is the loom of a frame pair), ``rotation`` (rad,
            from +columns towards +rows), ``valid``.
        """
        ref, cur = self._pair(reference, current)
        if isinstance(guess, Similarity):
            return self._core.similarity(ref, cur, guess)
        return self._core.similarity(ref, cur, _guess(guess))


class Snapshot:
    """A stored reference frame; every later frame is compared with it (:ref:`model-snapshot`).

    Tracking warm-starts each frame from the last trusted match and checks every match with
    the lock check (``lock``); see :meth:`displacement`.

    Parameters
    ----------
    i2a : I2A, optional
        The registration (default: :meth:`~snaphover.vision.I2A.accurate`).
    lock : snaphover.vision.LockParams, optional
        The lock check (default: ``LockParams()``).

    Raises
    ------
    ValueError
        For bad lock settings, naming the field.

    Examples
    --------
    >>> import snaphover as sh
    >>> from snaphover import testing
    >>> texture = testing.procedural_texture("brown", size=512, seed=2)
    >>> snap = sh.Snapshot()
    >>> snap.capture(testing.fourier_shift(texture, 0.0, 0.0))
    >>> dx, dy = snap.displacement(testing.fourier_shift(texture, -4.0, 2.0))
    >>> round(dx), round(dy), snap.last_match.state.name
    (-4, 2, 'tracking')
    """

    def __init__(self, i2a: Optional[I2A] = None, lock: Optional["LockParams"] = None) -> None:
        self.i2a = i2a if i2a is not None else I2A.accurate()
        self.lock = lock if lock is not None else LockParams()
        self.lock.validate()
        self._tracker = _core.SnapshotTracker(self.i2a._core.params, self.lock, False)
        self._reference: Optional[PreparedImage] = None
        self._last: Optional[Tuple[float, float]] = None
        self._last_similarity: Optional[Similarity] = None
        self._lost = False

    @property
    def captured(self) -> bool:
        """Whether a snapshot has been captured."""
        return self._reference is not None

    @property
    def reference(self) -> PreparedImage:
        """The snapshot, prefiltered; ValueError before :meth:`capture`."""
        return self._require()

    def _require(self) -> PreparedImage:
        if self._reference is None:
            raise ValueError("no snapshot captured yet: call capture(image) first")
        return self._reference

    def capture(self, image: ImageLike) -> None:
        """Store ``image`` (prefiltered once) as the snapshot; forgets the last match.

        Parameters
        ----------
        image : numpy.ndarray or snaphover.PreparedImage
            2-D uint8 or floating-point.
        """
        reference = self.i2a.prepare(image)
        self._tracker.capture(reference)  # raises if busy: then nothing here changes
        self._reference = reference
        self._last = None
        self._lost = False
        self._last_similarity = None

    def displacement(self, image: ImageLike, guess: Optional[Sequence[float]] = None,
                     warm_start: bool = True) -> Translation:
        """Content displacement (px) of ``image`` relative to the snapshot.

        Tracking (no ``guess``, ``warm_start``): started from the last trusted result and
        checked (``lock``, see :class:`~snaphover.vision.LockParams`): a match whose registered
        overlap does not correlate is re-registered from zero and with a wider search; if
        nothing passes, the result is ``(nan, nan)``, ``valid = False`` and :attr:`lost` is
        True (the next call starts from zero). :attr:`last_match` has the correlation and the
        lock state. With a ``guess`` or ``warm_start=False``: one registration from there,
        unchecked.

        Parameters
        ----------
        image : numpy.ndarray or snaphover.PreparedImage
            Of the snapshot's shape.
        guess : sequence of float, optional
            (dx, dy) in px to register from (unchecked).
        warm_start : bool, default True
            Track from the last trusted match; False: one registration from zero, unchecked.

        Returns
        -------
        Translation

        Raises
        ------
        ValueError
            Before :meth:`capture`, or for a bad image.
        """
        reference = self._require()
        if guess is None and warm_start:
            match = self._tracker.match(self.i2a.prepare(image))
            self._last = (match.fit.dx, match.fit.dy) if match.valid else None
            self._lost = not match.valid
            return Translation(match.fit.dx, match.fit.dy, match.valid)
        shift = self.i2a.translation(reference, image, guess)
        self._last = (shift.dx, shift.dy) if shift.valid else None
        return shift

    @property
    def last_match(self) -> "SnapshotMatch":
        """The last tracked match, a :class:`~snaphover.vision.SnapshotMatch`: ``fit`` (dx, dy),
        ``correlation``, ``state`` (:class:`~snaphover.LockState`: tracking, reacquired or
        lost)."""
        return self._tracker.last

    @property
    def lost(self) -> bool:
        """Whether the last tracked :meth:`displacement` found nothing trustworthy."""
        return self._lost

    def flow_field(self, image: ImageLike) -> FlowField:
        """The snapshot-to-current :class:`~snaphover.FlowField`, started from the last
        displacement; ValueError before :meth:`capture`."""
        reference = self._require()
        return self.i2a.flow_field(reference, image, guess=self._last)

    def similarity(self, image: ImageLike) -> Similarity:
        """Global :class:`~snaphover.Similarity` of ``image`` against the snapshot (see
        :meth:`~snaphover.vision.I2A.similarity`), started from the last valid similarity when there is one
        (tracking a sequence), else from the last displacement; ValueError before
        :meth:`capture`."""
        reference = self._require()
        if self._last_similarity is not None:
            sim = self.i2a.similarity(reference, image, guess=self._last_similarity)
        else:
            sim = self.i2a.similarity(reference, image, guess=self._last)
        self._last_similarity = sim if sim.valid else None
        return sim

    def scale_change(self, image: ImageLike) -> float:
        """Image scale change s of ``image`` relative to the snapshot (> 0: the image is
        magnified, the camera lower; :ref:`model-loom`), from the snapshot flow field."""
        return scale_change(self.flow_field(image))

    def height_ratio(self, image: ImageLike) -> float:
        """Height relative to the snapshot's, h / h_snap = 1 / (1 + s) (level camera)."""
        return height_ratio(self.scale_change(image))


def loom(field: FlowField) -> float:
    """Loom L = Zdot / Z per frame interval from a frame-to-frame flow field (:ref:`model-loom`).

    ``L = -(mean u right half - mean u left half) / (2 d)``, 2 d = distance between the halves'
    centroids (px). The halves are mirror pairs of grid points (same row, mirrored column,
    both valid), so image rotation cancels even where patches are invalid.

    Parameters
    ----------
    field : snaphover.FlowField
        Frame-to-frame flow (previous to current frame).

    Returns
    -------
    float
        Per frame interval (> 0 climbing); divide by the frame interval for 1/s. NaN if no
        mirror pair is valid.
    """
    return _core.loom(field)


def scale_change(field: FlowField) -> float:
    """Image scale change ``s = (u_R - u_L) / (2 d)`` of a snapshot-to-current field.

    Parameters
    ----------
    field : snaphover.FlowField

    Returns
    -------
    float
        s for an image magnified by 1 + s (> 0: the camera is lower than at the snapshot);
        equals ``-loom(field)``. NaN if no mirror pair is valid.
    """
    return _core.scale_change(field)


def height_ratio(s: float) -> float:
    """Height relative to the snapshot height from the scale change: ``1 / (1 + s)``.

    Exact for a level pinhole camera over flat ground; first order ``1 - s``.

    Parameters
    ----------
    s : float
        Scale change, > -1.

    Returns
    -------
    float

    Examples
    --------
    >>> from snaphover.vision import height_ratio
    >>> height_ratio(0.25)      # magnified by 1.25: at 0.8 of the snapshot height
    0.8
    """
    return _core.height_ratio(float(s))


def registration_correlation(reference: PreparedImage, current: PreparedImage, fit: Similarity,
                             level: int = 2) -> Tuple[float, float]:
    """The lock check's numbers for one registration (:ref:`model-snapshot`).

    A correct registration of the same ground correlates near 1, a wrong one like unrelated
    texture (the lock check of :class:`~snaphover.vision.Snapshot`).

    Parameters
    ----------
    reference, current : snaphover.PreparedImage
        Prepared by one I2A (accurate mode, for the pyramid).
    fit : snaphover.Similarity
        ``current`` mapped by this; a translation is ``Similarity(dx, dy)``.
    level : int, default 2
        Pyramid level of the check.

    Returns
    -------
    tuple of float
        ``(ncc, overlap)``: the normalised cross-correlation of the registered overlap and
        the overlap as a fraction of the level's image; NaN if the overlap is empty or
        textureless.
    """
    return cast(Tuple[float, float], tuple(_core.registration_correlation(reference, current, fit, int(level))))


def attitude_shift_px(euler: Sequence[float], euler_ref: Sequence[float], focal_px: float) -> np.ndarray:
    """Derotation: the content shift at the image centre caused by an attitude change.

    A tilt moves the centre's content by ``f * (roll, pitch)`` in that frame's image (small
    tilts); the reference's offset is fixed on the ground, so it is turned by the heading
    change before differencing. Subtract the result from a measured displacement to leave the
    translation (the closed loop does, with ``derotate``).

    Parameters
    ----------
    euler : sequence of float
        The current image's (roll, pitch, yaw), rad.
    euler_ref : sequence of float
        The reference image's (roll, pitch, yaw), rad.
    focal_px : float
        Focal length, px (> 0).

    Returns
    -------
    numpy.ndarray
        (2,) shift (+columns, +rows), px.

    Raises
    ------
    ValueError
        For angles that are not 3 finite numbers each, or a focal length that is not positive.
    """
    e = np.asarray(euler, dtype=float)
    e_ref = np.asarray(euler_ref, dtype=float)
    for name, v in (("euler", e), ("euler_ref", e_ref)):
        if v.shape != (3,) or not np.isfinite(v).all():
            raise ValueError(f"{name} must be 3 finite (roll, pitch, yaw) in rad, got {v!r}")
    return np.asarray(_core.attitude_shift_px(e, e_ref, _positive(focal_px, "focal_px")))


def _positive(value: float, name: str) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be positive and finite, got {value}")
    return value


def px_to_rad(px: npt.ArrayLike, focal_px: float) -> FloatOrArray:
    """Image displacement (px) to angle (rad), small-angle, at the image centre.

    Parameters
    ----------
    px : array_like
        Displacements, px.
    focal_px : float
        Focal length, px (> 0).

    Returns
    -------
    float or numpy.ndarray
        rad, of the shape of ``px``.

    Raises
    ------
    ValueError
        For a focal length that is not positive and finite.
    """
    rad: FloatOrArray = np.asarray(px, dtype=float) / _positive(focal_px, "focal_px")
    return rad


def rad_to_m(rad: npt.ArrayLike, height: float) -> FloatOrArray:
    """Angle (rad) to ground distance (m) at ``height`` (m, > 0); ValueError otherwise."""
    metres: FloatOrArray = np.asarray(rad, dtype=float) * _positive(height, "height")
    return metres


def px_to_m(px: npt.ArrayLike, focal_px: float, height: float) -> FloatOrArray:
    """Image displacement (px) to ground distance (m) at ``height`` (m): px h / f.

    Examples
    --------
    >>> from snaphover.vision import px_to_m
    >>> float(px_to_m(10.0, focal_px=400.0, height=2.0))
    0.05
    """
    return rad_to_m(px_to_rad(px, focal_px), height)


def flow_px_to_rad_s(px_per_frame: npt.ArrayLike, focal_px: float, frame_rate: float) -> FloatOrArray:
    """Optic flow, px per frame, to rad/s for focal length ``focal_px`` (px) and
    ``frame_rate`` (frames/s, > 0)."""
    return px_to_rad(px_per_frame, focal_px) * _positive(frame_rate, "frame_rate")


def image_to_body(dx_px: npt.ArrayLike, dy_px: npt.ArrayLike, focal_px: float,
                  height: float) -> Tuple[FloatOrArray, FloatOrArray]:
    """Content displacement (columns, rows) in px to the camera's translation (m) in body axes.

    For a level downward camera the ground content moves by ``(-f dy_b / h, +f dx_b / h)``, so
    ``dx_b = +rows h / f`` and ``dy_b = -cols h / f`` (x forward, y right). The conversion is
    the closed loop's own (cpp/vision/geometry.hpp).

    Parameters
    ----------
    dx_px, dy_px : array_like
        Content displacement, +columns and +rows, px (broadcast together).
    focal_px : float
        Focal length, px (> 0).
    height : float
        Height above the ground, m (> 0).

    Returns
    -------
    tuple
        ``(dx_b, dy_b)``, m: floats for scalar inputs, else arrays of the broadcast shape.

    Raises
    ------
    ValueError
        For a focal length or height that is not positive and finite.

    Examples
    --------
    >>> import snaphover as sh
    >>> sh.image_to_body(10.0, 5.0, focal_px=100.0, height=2.0)
    (0.1, -0.2)
    """
    cols, rows = np.broadcast_arrays(np.asarray(dx_px, dtype=float), np.asarray(dy_px, dtype=float))
    px = np.column_stack([cols.ravel(), rows.ravel()])
    body = _core.image_to_body(px, _positive(focal_px, "focal_px"), _positive(height, "height"))
    return _shaped(body[:, 0], cols.shape), _shaped(body[:, 1], cols.shape)


def image_to_ned(dx_px: npt.ArrayLike, dy_px: npt.ArrayLike, focal_px: float, height: float,
                 yaw: float) -> Tuple[FloatOrArray, FloatOrArray]:
    """As :func:`~snaphover.vision.image_to_body`, turned to (north, east) by the heading ``yaw`` (rad): what the
    closed loop does with every flow and snapshot displacement.

    Returns
    -------
    tuple
        ``(north, east)``, m: floats for scalar inputs, else arrays.

    Raises
    ------
    ValueError
        For a yaw that is not finite, or a focal length or height that is not positive.
    """
    yaw = float(yaw)
    if not math.isfinite(yaw):
        raise ValueError(f"yaw must be finite, got {yaw}")
    cols, rows = np.broadcast_arrays(np.asarray(dx_px, dtype=float), np.asarray(dy_px, dtype=float))
    px = np.column_stack([cols.ravel(), rows.ravel()])
    ned = _core.image_to_ned(px, _positive(focal_px, "focal_px"), _positive(height, "height"), yaw)
    return _shaped(ned[:, 0], cols.shape), _shaped(ned[:, 1], cols.shape)


def _shaped(values: np.ndarray, shape: Tuple[int, ...]) -> FloatOrArray:
    """values in the broadcast input shape; a float for scalar inputs."""
    return float(values[0]) if shape == () else values.reshape(shape)


def mean_flow(field: FlowField) -> np.ndarray:
    """Mean ``(u, v)`` (px) of the valid vectors of a :class:`~snaphover.FlowField`, a (2,)
    array; NaN if none is valid (the closed loop's frame-to-frame flow with a flow field)."""
    return np.asarray(_core.mean_flow(field))


# ---------------------------------------------------------------------------------------------
# Test imagery moved to snaphover.testing; these names keep working for one release.

def _moved(name: str) -> Callable[..., Any]:
    def forward(*args: Any, **kwargs: Any) -> Any:
        import warnings

        from . import testing

        warnings.warn(f"snaphover.vision.{name} is deprecated: use snaphover.testing.{name}", DeprecationWarning,
                      stacklevel=2)
        return getattr(testing, name)(*args, **kwargs)

    forward.__name__ = name
    forward.__doc__ = f"Deprecated: :func:`snaphover.testing.{name}`."
    return forward


procedural_texture = _moved("procedural_texture")
fourier_shift = _moved("fourier_shift")
warp_bilinear = _moved("warp_bilinear")


# Renamed: the registration result is a Translation, as in the core.
_RENAMED = {"Shift": "Translation"}


def __getattr__(name: str) -> Any:
    if name in _RENAMED:
        import warnings

        warnings.warn(f"snaphover.vision.{name} is deprecated: use snaphover.vision.{_RENAMED[name]}",
                      DeprecationWarning, stacklevel=2)
        return globals()[_RENAMED[name]]
    raise AttributeError(f"module 'snaphover.vision' has no attribute {name!r}")
