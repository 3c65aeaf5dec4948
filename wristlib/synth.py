"""A simulated wrist capture with a known ground truth, made as the paper's Section 3.1 describes.

The paper's capture is not public. :func:`simulate_capture` makes one like it: four markers,
``q1``, ``q2``, ``q3`` on the forearm over the radius and ``p`` on the back of the hand between
the 2nd and 3rd metacarpals, 60 s at 60 Hz (3600 frames), while the hand goes through
flexion–extension, radial–ulnar deviation and circumduction and the forearm itself moves about
the laboratory.

The ground truth (:class:`CaptureTruth`) is expressed in the **forearm frame of eq. (1)** built
from the artefact-free forearm markers. By construction ``q1`` is its origin, ``q2`` lies on
``+x'`` (distal, towards the hand) and ``q3`` in the ``x'z'`` plane on the side that makes the
normal ``(q2 - q1) x (q3 - q1)`` point along ``+y'`` (palmar, into the forearm, since the
markers sit on the dorsal skin).

The hand model
--------------
Before noise the hand marker lies on an ellipsoid with semi-axes ``radii`` (the paper's estimate
0.110, 0.0773, 0.0614 m) about ``center``, with unit axes the columns ``e1, e2, e3`` of ``axes``
(all fixed in the forearm frame). A wrist posture is two angles, flexion ``α`` and deviation
``β`` (radians), and the marker is at ::

    p'(α, β) = center + axes @ diag(radii) @ u(α, β),
    u(α, β) = (cos β cos α, cos β sin α, sin β).

So ``α`` is the *parametric* (eccentric) angle of the flexion ellipse in the ``e1 e2`` plane;
the polar angle of the marker about the centre in that plane is
``atan2(r2 sin α, r1 cos α)``, the relation of eq. (17). Flexion (``α > 0``) moves the marker
along ``+e2`` (palmar), extension along ``-e2``; radial deviation (``β > 0``) moves it along
``+e3``, ulnar deviation along ``-e3``. The ellipsoid's ``y`` axis (``e2``) is thus
flexion–extension and its ``z`` axis (``e3``) abduction–adduction, the paper's axis roles
(Section 3.3). The per-frame angles are stored in the truth as ``flexion_rad`` and
``deviation_rad``; :func:`hand_path` recomputes the noise-free marker path from them.

The optional central depression (the paper's Section 5 remark that the real wrist is an
ellipsoid with a hollow in the middle) pushes the surface inwards along its normal by
``depth * exp(-((α - α0)² + (β - β0)²) / (2 width²))``, centred on the middle of the ranges.

Noise and artefacts
-------------------
* measurement noise: independent Gaussian, standard deviation ``noise_m`` per coordinate of
  every marker (the paper's calibration error, 0.2 mm);
* soft-tissue artefact (off by default): every marker slides over the bone by up to
  ``soft_tissue_m``, smoothly and in step with the wrist angles, as skin over tendons does;
* drop-outs (off by default): runs of NaN frames covering ``dropout_fraction`` of each marker.

Each has its own random stream spawned from ``seed``, so switching one on leaves the others
unchanged.

The second mechanism: a two-axis wrist
--------------------------------------
``simulate_capture(mechanism="two_axis")`` replaces the ellipsoid by the model most of
biomechanics uses for the wrist: the hand turns by ``α`` about a flexion–extension axis fixed
in the forearm and by ``β`` about a radial–ulnar deviation axis carried by it, ::

    p'(α, β) = c1 + R(a1, α) [(c2 - c1) + R(a2, β) (m0 - c2)],

where the line ``(c1, a1)`` is the flexion axis, ``(c2, a2)`` the deviation axis at rest,
``m0`` the marker at rest and ``R(a, θ)`` a turn by ``θ`` about the unit vector ``a``. The two
axes do not intersect: their common perpendicular, of length ``offset_m``, runs along the
forearm (``e1``), the deviation axis distal of the flexion axis when the offset is positive;
and they are ``axes_angle_rad`` from perpendicular. :data:`TWO_AXIS_OFFSET_M` and
:data:`TWO_AXIS_SKEW_RAD` lie within what the wrist-kinematics literature reports: a common
perpendicular "as large as 6 mm in some individuals" (Brumbaugh et al. 1982), axes that are
not perpendicular (Nichols et al. 2013). The flexion axis passes through
:data:`DEFAULT_CENTER_M` along ``e3`` of :data:`DEFAULT_AXES`, and the marker at rest sits
:data:`TWO_AXIS_LEVER_M` along ``e1`` from it, where the ellipsoid truth has its marker at
rest, so both truths start from the same posture and go through the same protocol, with ``α``
and ``β`` now the hand's rotations about the two axes. The path lies on the surface swept by
the deviation circle turning about the flexion axis, which is not an ellipsoid (with no offset
and perpendicular axes it is a sphere).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from . import _checks, lie
from ._checks import positive, require
from .capture import Capture
from .errors import FileFormatError, WristlibError

__all__ = ["PAPER_RADII_M", "PAPER_NOISE_M", "DEFAULT_SEED", "DEFAULT_CENTER_M", "DEFAULT_AXES",
           "FOREARM_MARKERS_M", "FLEXION_RANGE_RAD", "DEVIATION_RANGE_RAD", "CROSSTALK_RAD",
           "DEPRESSION_WIDTH_RAD", "SEGMENT_NAMES", "MECHANISMS", "TWO_AXIS_OFFSET_M",
           "TWO_AXIS_SKEW_RAD", "TWO_AXIS_LEVER_M", "CaptureTruth", "TwoAxisTruth",
           "two_axis_point", "simulate_capture", "ellipsoid_point", "hand_surface", "hand_path",
           "segment_mask", "load_truth", "save_truth"]

#: Semi-axes of the paper's estimated wrist ellipsoid (Section 3.3), metres.
PAPER_RADII_M = (0.110, 0.0773, 0.0614)
#: Calibration error of the paper's capture system (Section 3.1), metres.
PAPER_NOISE_M = 2e-4
#: The seed of the book's capture (the paper's year).
DEFAULT_SEED = 2009
#: Ellipsoid centre in the forearm frame, metres: 13.5 cm distal of q1 (3.5 cm beyond q2),
#: 1.8 cm under the skin, i.e. in the carpus just beyond the end of the radius.
DEFAULT_CENTER_M = (0.135, 0.018, 0.004)
#: Ellipsoid axes in the forearm frame (columns e1, e2, e3): tilted a little from (x', y', z')
#: so that a fit has a general orientation to find: the rotation of rotation vector
#: (0.06, 0.04, -0.15) rad, ``lie.exp_so3`` of it to 1e-16. Written out to the last bit, as
#: the book's truth files hold it, so that ``wristlib simulate`` remakes them byte for byte
#: (``tests/test_synth.py`` checks that it is that rotation).
DEFAULT_AXES = np.array([
    (0.9879777897464652, 0.15050569103655437, 0.035325966841667264),
    (-0.14811122592381715, 0.9869800959494914, -0.06271646478299583),
    (-0.044305211014431814, 0.05673030200115279, 0.9974059961278681),
])
#: Forearm markers in the forearm frame (metres): the frame of eq. (1) they define is the
#: frame itself, which is what makes the ground truth a forearm-frame truth.
FOREARM_MARKERS_M = {"q1": (0.0, 0.0, 0.0), "q2": (0.10, 0.0, 0.0), "q3": (0.05, 0.0, -0.04)}
#: Flexion (+, palmar) and extension (−) reached, radians: the paper's −70° to +60° (Section 5).
FLEXION_RANGE_RAD = (float(np.deg2rad(-70.0)), float(np.deg2rad(60.0)))
#: Ulnar (−) and radial (+) deviation reached, radians: −25° to +15°.
DEVIATION_RANGE_RAD = (float(np.deg2rad(-25.0)), float(np.deg2rad(15.0)))
#: Deviation that accompanies flexion (and flexion that accompanies deviation), radians.
CROSSTALK_RAD = float(np.deg2rad(3.0))
#: Angular width (standard deviation) of the optional central depression, radians.
DEPRESSION_WIDTH_RAD = float(np.deg2rad(20.0))
#: The motion segments, in order, with their share of the trial and the period of one cycle (s).
SEGMENT_NAMES = ("flexion_extension", "radial_ulnar_deviation", "circumduction")
_SEGMENT_SHARE = (1 / 3, 1 / 4, 5 / 12)
#: The mechanisms :func:`simulate_capture` can simulate.
MECHANISMS = ("ellipsoid", "two_axis")
#: Length of the common perpendicular of the two axes, m (deviation axis distal of flexion):
#: the largest offset Brumbaugh et al. (1982) report between the wrist's two screw axes.
TWO_AXIS_OFFSET_M = 0.006
#: How far the two axes are from perpendicular, radians (5°).
TWO_AXIS_SKEW_RAD = float(np.deg2rad(5.0))
#: Distance of the hand marker at rest from the flexion axis, m (the ellipsoid truth's
#: marker at rest is as far from its centre).
TWO_AXIS_LEVER_M = 0.110
_SEGMENT_PERIOD_S = (4.0, 3.0, 5.0)
# Forearm sway in the laboratory: rotation-vector amplitudes (rad) about x', y', z' and
# translation amplitudes (m), each at its own slow frequency (Hz), incommensurate so the pose
# never repeats.
_SWAY_ROTATION_RAD = np.array([0.30, 0.12, 0.18])
_SWAY_ROTATION_HZ = np.array([0.050, 0.029, 0.037])
_SWAY_TRANSLATION_M = np.array([0.06, 0.04, 0.03])
_SWAY_TRANSLATION_HZ = np.array([0.021, 0.033, 0.043])
# Where the forearm rests: x' along the laboratory X, the palm (+y') down, at table height.
_LAB_ROTATION = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
_LAB_ORIGIN_M = np.array([0.30, 0.20, 0.95])


#: Bounds that catch parameters given in the wrong unit (millimetres for metres, degrees for
#: radians) without limiting any real wrist, and a bound on the memory of one simulation.
MAX_RADIUS_M = 1.0
MAX_CENTER_M = 2.0
MAX_CROSSTALK_RAD = 0.5
MAX_FRAMES = 10_000_000


def _tolist(value):
    """An array (or NumPy scalar) as the list (or number) JSON writes."""
    return value.tolist()


# How a truth file's fields are read (by key): arrays by their shape ((-1,): one value per
# frame), the others by a converter, float when the key is in neither table.
_SHAPES = {"flexion_rad": (-1,), "deviation_rad": (-1,), "flexion_range_rad": (2,),
           "deviation_range_rad": (2,), "center": (3,), "axes": (3, 3), "radii": (3,),
           "depression_center_rad": (2,), "flexion_axis_point": (3,), "flexion_axis": (3,),
           "deviation_axis_point": (3,), "deviation_axis": (3,), "marker_rest": (3,)}
_CONVERT = {"seed": int, "n_frames": int, "mechanism": str, "parametrisation": str,
            "segments": lambda value: tuple(dict(seg) for seg in value),
            "forearm_markers": lambda value: {str(name): np.asarray(xyz, float).reshape(3)
                                              for name, xyz in value.items()}}


@dataclass(frozen=True, eq=False)
class _Truth:
    """What the two truths share: their common fields, reading by key, JSON and its checks.

    A subclass is a frozen dataclass whose own fields come first in its files (``_LEAD`` of
    them before the common ones, the rest after); ``_check`` says what its fields must satisfy
    together. A file's fields are read through ``_SHAPES`` and ``_CONVERT``.
    """

    noise_m: float
    seed: int
    rate_hz: float
    duration_s: float
    n_frames: int
    segments: tuple
    flexion_rad: np.ndarray
    deviation_rad: np.ndarray
    flexion_range_rad: np.ndarray
    deviation_range_rad: np.ndarray
    crosstalk_rad: float
    forearm_markers: dict
    soft_tissue_m: float
    dropout_fraction: float

    _LEAD = 0

    def __getitem__(self, key: str):
        if key not in self.keys():
            raise KeyError(f"no field {key!r} in the truth; fields: {', '.join(self.keys())}")
        return getattr(self, key)

    def keys(self) -> list[str]:
        """Field names, as for a dict, in the order of the truth file."""
        names = [f.name for f in fields(self)]
        common = len(fields(_Truth))
        return names[common:common + self._LEAD] + names[:common] + names[common + self._LEAD:]

    def __contains__(self, key) -> bool:
        return key in self.keys()

    def to_dict(self) -> dict:
        """Plain JSON-able values (lists for arrays), in the order of the truth file."""
        # Through JSON text and back: floats survive it exactly, tuples become lists.
        values = {key: getattr(self, key) for key in self.keys()}
        return json.loads(json.dumps(values, default=_tolist))

    @classmethod
    def from_dict(cls, data: dict):
        """Inverse of :meth:`to_dict`, checking every field as :func:`simulate_capture` would.

        Raises
        ------
        WristlibError
            A field missing, of the wrong type or shape, or inconsistent with the others.
        """
        require(isinstance(data, dict), f"a truth is a JSON object of fields; got "
                                        f"{type(data).__name__}")
        names = {f.name for f in fields(cls)}
        missing = sorted(names - set(data) - {"parametrisation"})
        kind = "two-axis truth" if cls is TwoAxisTruth else "truth"
        require(not missing, f"the {kind} lacks the field(s) {missing}")
        values = {key: _read_field(key, data[key]) for key in names & set(data)}
        require(values["rate_hz"] > 0, f"the truth's rate_hz must be positive, got "
                                       f"{values['rate_hz']}")
        n = values["n_frames"]
        for key in ("flexion_rad", "deviation_rad"):
            require(len(values[key]) == n, f"the truth has n_frames = {n} but "
                                           f"{len(values[key])} values of {key}")
        for seg in values["segments"]:
            require({"name", "start_s", "stop_s"} <= set(seg), f"each segment of the truth "
                    f"needs name, start_s and stop_s; got {seg}")
        cls._check(values)
        return cls(**values)

    @classmethod
    def _check(cls, values: dict) -> None:
        """What the fields of this kind of truth must satisfy together."""


@dataclass(frozen=True, eq=False)
class CaptureTruth(_Truth):
    """The ground truth of a simulated capture, in the forearm frame of eq. (1).

    Read fields as attributes or by key (``truth.center`` or ``truth["center"]``).

    Attributes
    ----------
    center : (3,) array, m
    axes : (3, 3) array
        Columns are the unit axes e1, e2, e3, in the order of ``radii``.
    radii : (3,) array, m
    noise_m : float
        Standard deviation of the measurement noise per coordinate, m.
    seed : int
    rate_hz : float
    duration_s : float
    n_frames : int
    segments : tuple of dict
        ``{"name", "start_s", "stop_s"}`` per motion segment; a frame at time ``t`` belongs to
        the segment with ``start_s <= t < stop_s`` (the last one includes its stop).
    flexion_rad, deviation_rad : (n_frames,) arrays
        The wrist angles ``α``, ``β`` of every frame (module docstring).
    flexion_range_rad, deviation_range_rad : (2,) arrays
        (lowest, highest) angle the motion reaches.
    crosstalk_rad : float
        Amplitude of the deviation that accompanies flexion (and vice versa).
    forearm_markers : dict of str to (3,) arrays, m
        The forearm markers in the forearm frame, free of artefact.
    soft_tissue_m, dropout_fraction, depression_depth_m, depression_width_rad : float
    depression_center_rad : (2,) array
        (α0, β0) of the depression.
    forearm_motion : float
        Scale of the forearm's sway in the laboratory (0: the forearm stands still).
    parametrisation : str
        The formula of the hand model.
    """

    center: np.ndarray
    axes: np.ndarray
    radii: np.ndarray
    depression_depth_m: float
    depression_width_rad: float
    depression_center_rad: np.ndarray
    forearm_motion: float
    parametrisation: str = ("p' = center + axes @ diag(radii) @ (cos(dev) cos(flex), "
                            "cos(dev) sin(flex), sin(dev)) - depression * normal")

    _LEAD = 3

    @classmethod
    def _check(cls, values: dict) -> None:
        require(np.all(values["radii"] > 0), f"the truth's radii must be positive, got "
                                             f"{values['radii'].tolist()}")
        _checks.rotation(values["axes"], "the truth's axes", "its columns are the unit axes")


@dataclass(frozen=True, eq=False)
class TwoAxisTruth(_Truth):
    """The ground truth of a two-axis capture, in the forearm frame of eq. (1).

    Read fields as attributes or by key, like :class:`CaptureTruth`.

    Attributes
    ----------
    mechanism : str
        ``"two_axis"``.
    flexion_axis_point, flexion_axis : (3,) arrays
        A point of the flexion–extension axis (m) and its unit direction, fixed in the forearm.
    deviation_axis_point, deviation_axis : (3,) arrays
        The same for the radial–ulnar deviation axis at rest (``α = 0``); it turns with ``α``.
    marker_rest : (3,) array, m
        The hand marker at ``α = β = 0``.
    offset_m : float
        Length of the common perpendicular of the two axes (signed: > 0 when the deviation
        axis is distal of the flexion axis).
    axes_angle_rad : float
        The angle between the two axes (π/2 for perpendicular axes).
    noise_m, seed, rate_hz, duration_s, n_frames, segments, flexion_rad, deviation_rad,
    flexion_range_rad, deviation_range_rad, crosstalk_rad, forearm_markers, soft_tissue_m,
    dropout_fraction, forearm_motion
        As in :class:`CaptureTruth`; ``flexion_rad`` and ``deviation_rad`` are the hand's
        rotations about the two axes.
    parametrisation : str
    """

    mechanism: str
    flexion_axis_point: np.ndarray
    flexion_axis: np.ndarray
    deviation_axis_point: np.ndarray
    deviation_axis: np.ndarray
    marker_rest: np.ndarray
    offset_m: float
    axes_angle_rad: float
    forearm_motion: float
    parametrisation: str = ("p' = c1 + R(a1, flex) [(c2 - c1) + R(a2, dev) (m0 - c2)] with "
                            "(c1, a1) the flexion axis, (c2, a2) the deviation axis at rest, "
                            "m0 the marker at rest")

    _LEAD = 8

    @classmethod
    def _check(cls, values: dict) -> None:
        require(values["mechanism"] == "two_axis", f"a two-axis truth has mechanism "
                f"'two_axis', got {values['mechanism']!r}")
        for key in ("flexion_axis", "deviation_axis"):
            require(abs(np.linalg.norm(values[key]) - 1) <= 1e-9,
                    f"the truth's {key} must be a unit vector")


def _read_field(key: str, value):
    """One field of a truth file as the truths hold it."""
    shape = _SHAPES.get(key)
    if shape == (-1,):
        return _checks.shaped(value, (), f"the truth's {key}", "radians, one per frame",
                              leading=1)
    if shape is not None:
        return _checks.shaped(value, shape, f"the truth's {key}", "SI units", leading=0)
    try:
        return _CONVERT.get(key, float)(value)
    except (TypeError, ValueError, AttributeError) as err:
        raise WristlibError(f"the truth's field {key!r} is malformed ({value!r:.60}): "
                            f"{err}") from None


def ellipsoid_point(flexion_rad, deviation_rad, center, axes, radii) -> np.ndarray:
    """The hand marker on the ellipsoid, ``center + axes @ diag(radii) @ u(α, β)``.

    Parameters
    ----------
    flexion_rad, deviation_rad : (...) arrays
        ``α`` and ``β`` in radians (broadcast together).
    center : (3,) array, m
    axes : (3, 3) array, columns the unit axes
    radii : (3,) array, m

    Returns
    -------
    (..., 3) array, m

    Examples
    --------
    At rest (``α = β = 0``) the marker is one radius along the first axis:

    >>> import numpy as np
    >>> ellipsoid_point(0.0, 0.0, [0, 0, 0], np.eye(3), [0.11, 0.08, 0.06])
    array([0.11, 0.  , 0.  ])
    """
    u = _direction(flexion_rad, deviation_rad)
    return np.asarray(center, float) + (u * np.asarray(radii, float)) @ np.asarray(axes, float).T


def _direction(alpha, beta) -> np.ndarray:
    """``u(α, β) = (cos β cos α, cos β sin α, sin β)``, (..., 3), the angles broadcast."""
    alpha, beta = np.broadcast_arrays(np.asarray(alpha, float), np.asarray(beta, float))
    return np.stack([np.cos(beta) * np.cos(alpha), np.cos(beta) * np.sin(alpha), np.sin(beta)],
                    -1)


def two_axis_point(flexion_rad, deviation_rad, flexion_axis_point, flexion_axis,
                   deviation_axis_point, deviation_axis, marker_rest) -> np.ndarray:
    """The hand marker of the two-axis wrist (module docstring).

    ``c1 + R(a1, α) [(c2 - c1) + R(a2, β) (m0 - c2)]``: the deviation axis ``(c2, a2)`` is
    carried by the flexion turn about ``(c1, a1)``.

    Parameters
    ----------
    flexion_rad, deviation_rad : (...) arrays
        ``α``, ``β`` in radians (broadcast together).
    flexion_axis_point, flexion_axis, deviation_axis_point, deviation_axis, marker_rest
        (3,) arrays: ``c1``, unit ``a1``, ``c2``, unit ``a2``, ``m0`` (m).

    Returns
    -------
    (..., 3) array, m
    """
    alpha, beta = np.broadcast_arrays(np.asarray(flexion_rad, float),
                                      np.asarray(deviation_rad, float))
    c1, a1, c2, a2, m0 = (np.asarray(v, float) for v in (
        flexion_axis_point, flexion_axis, deviation_axis_point, deviation_axis, marker_rest))
    # Rodrigues' formula, eq. (12), turns about each unit axis.
    inner = (c2 - c1) + (lie.exp_so3(a2, beta) @ (m0 - c2)[:, None])[..., 0]
    return c1 + (lie.exp_so3(a1, alpha) @ inner[..., None])[..., 0]


def _two_axis_geometry(center, axes, offset, skew) -> dict:
    """The two-axis truth's own fields, its wrist placed in the ellipsoid truth's frame."""
    e1, e2, e3 = axes.T
    # Flexion (α > 0) turns the distal marker towards +e2 (palmar), so it is about +e3; radial
    # deviation (β > 0) towards +e3, so about -e2. Tilting a2 towards e3 keeps it normal to
    # e1, so the offset along e1 stays the common perpendicular of the two lines.
    a2 = -np.cos(skew) * e2 + np.sin(skew) * e3
    return dict(flexion_axis_point=center, flexion_axis=e3,
                deviation_axis_point=center + offset * e1, deviation_axis=a2,
                marker_rest=center + TWO_AXIS_LEVER_M * e1,
                axes_angle_rad=float(np.arccos(np.clip(e3 @ a2, -1, 1))))


def hand_surface(truth: CaptureTruth | TwoAxisTruth, flexion_rad, deviation_rad) -> np.ndarray:
    """The noise-free hand marker in the forearm frame for given angles, depression included.

    Parameters
    ----------
    truth : CaptureTruth or TwoAxisTruth
    flexion_rad, deviation_rad : (...) arrays, radians

    Returns
    -------
    (..., 3) array, m
    """
    if isinstance(truth, TwoAxisTruth):
        return two_axis_point(flexion_rad, deviation_rad, truth.flexion_axis_point,
                              truth.flexion_axis, truth.deviation_axis_point,
                              truth.deviation_axis, truth.marker_rest)
    alpha, beta = flexion_rad, deviation_rad
    point = ellipsoid_point(alpha, beta, truth.center, truth.axes, truth.radii)
    if truth.depression_depth_m == 0:
        return point
    # The outward normal of x^T A^-2 x = 1 at axes·diag(r)·u is axes·diag(1/r)·u.
    normal = (_direction(alpha, beta) / truth.radii) @ truth.axes.T
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    (a0, b0), width = truth.depression_center_rad, truth.depression_width_rad
    bump = truth.depression_depth_m * np.exp(-((alpha - a0) ** 2 + (beta - b0) ** 2)
                                             / (2 * width**2))
    return point - bump[..., None] * normal


def hand_path(truth: CaptureTruth) -> np.ndarray:
    """The noise-free hand marker of every frame in the forearm frame, (n_frames, 3) m."""
    return hand_surface(truth, truth.flexion_rad, truth.deviation_rad)


def segment_mask(truth: CaptureTruth, name: str) -> np.ndarray:
    """(n_frames,) bool: the frames of the motion segment ``name`` (e.g. flexion_extension)."""
    time = np.arange(truth.n_frames) / truth.rate_hz
    found = [i for i, seg in enumerate(truth.segments) if seg["name"] == name]
    require(found, f"no segment {name!r}; the segments are "
                   f"{', '.join(seg['name'] for seg in truth.segments)}")
    return np.any([_in_segment(truth.segments, i, time) for i in found], axis=0)


def _in_segment(segments, index: int, time: np.ndarray) -> np.ndarray:
    """(n,) bool: ``start_s <= t < stop_s`` of segment ``index`` (the last includes its stop)."""
    seg = segments[index]
    below = time <= seg["stop_s"] if index == len(segments) - 1 else time < seg["stop_s"]
    return (time >= seg["start_s"]) & below


def _smootherstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6 * x - 15) + 10)


def _angles(time, duration, flex_range, dev_range, crosstalk):
    """Per-frame wrist angles and the segments (module docstring)."""
    alpha, beta = np.zeros_like(time), np.zeros_like(time)
    flex_mid, flex_amp = flex_range.mean(), np.ptp(flex_range) / 2
    dev_mid, dev_amp = dev_range.mean(), np.ptp(dev_range) / 2
    segments, start = [], 0.0
    for name, share, period in zip(SEGMENT_NAMES, _SEGMENT_SHARE, _SEGMENT_PERIOD_S, strict=True):
        last = name == SEGMENT_NAMES[-1]
        stop = duration if last else start + share * duration
        length = stop - start
        inside = (time >= start) & ((time < stop) | last)
        s = (time[inside] - start) / length
        phase = 2 * np.pi * max(1, round(length / period)) * s
        sin, cos = np.sin(phase), np.cos(phase)
        # (flexion, deviation) of each segment. Extension comes with radial, flexion with ulnar
        # deviation (the dart-thrower's coupling of the real wrist).
        a, b = {"flexion_extension": (flex_mid + flex_amp * sin, -crosstalk * sin),
                "radial_ulnar_deviation": (crosstalk * sin, dev_mid + dev_amp * sin),
                "circumduction": (flex_mid + flex_amp * sin, dev_mid + dev_amp * cos)}[name]
        # Each segment starts and ends at the neutral posture with zero velocity, so segments
        # join smoothly: the envelope rises over the first and falls over the last second
        # (a quarter of the segment if it is shorter than 4 s).
        ramp = min(1.0, length / 4) / length
        envelope = _smootherstep(s / ramp) * _smootherstep((1 - s) / ramp)
        alpha[inside], beta[inside] = envelope * a, envelope * b
        segments.append({"name": name, "start_s": float(start), "stop_s": float(stop)})
        start = stop
    return alpha, beta, tuple(segments)


def _forearm_pose(time, scale, rng):
    """Rotation (n, 3, 3) and origin (n, 3) of the forearm frame in the laboratory."""
    phases = rng.uniform(0, 2 * np.pi, size=(2, 3))
    rotvec = scale * _SWAY_ROTATION_RAD * np.sin(2 * np.pi * _SWAY_ROTATION_HZ * time[:, None]
                                                 + phases[0])
    # The sway is about the forearm's own axes, so it composes on the right of the rest pose.
    rotation = _LAB_ROTATION @ lie.exp_so3(rotvec)
    origin = _LAB_ORIGIN_M + scale * _SWAY_TRANSLATION_M * np.sin(
        2 * np.pi * _SWAY_TRANSLATION_HZ * time[:, None] + phases[1])
    return rotation, origin


def _soft_tissue(truth: _Truth, rng, count):
    """(count, n, 3) smooth marker slides in the forearm frame, following the wrist angles."""
    directions = rng.normal(size=(count, 2, 3))
    directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
    a = truth.flexion_rad / np.max(np.abs(truth.flexion_range_rad))
    b = truth.deviation_rad / np.max(np.abs(truth.deviation_range_rad))
    # Half of the amplitude per angle, so the slide never exceeds `soft_tissue_m`.
    return 0.5 * truth.soft_tissue_m * (a[None, :, None] * directions[:, None, 0]
                                        + b[None, :, None] * directions[:, None, 1])


def _dropouts(n, fraction, mean_run, rng):
    """(n,) bool: runs of missing frames covering ``round(fraction * n)`` frames."""
    missing = np.zeros(n, dtype=bool)
    target = int(round(fraction * n))
    count = 0  # kept up to date run by run: a sum over all frames per run would be quadratic
    while count < target:
        length = max(1, int(round(rng.exponential(mean_run))))
        start = int(rng.integers(0, n))
        run = missing[start:start + length]
        count += int(run.size - np.count_nonzero(run))
        run[:] = True
    # Trim the last run so that exactly the target is missing: the fraction is a promise.
    missing[np.flatnonzero(missing)[target:]] = False
    return missing


def simulate_capture(*, duration_s: float = 60.0, rate_hz: float = 60.0, radii_m=PAPER_RADII_M,
                     center_m=DEFAULT_CENTER_M, axes=None, flexion_range_rad=FLEXION_RANGE_RAD,
                     deviation_range_rad=DEVIATION_RANGE_RAD, crosstalk_rad: float = CROSSTALK_RAD,
                     noise_m: float = PAPER_NOISE_M, soft_tissue_m: float = 0.0,
                     dropout_fraction: float = 0.0, dropout_mean_run_s: float = 0.2,
                     depression_depth_m: float = 0.0,
                     depression_width_rad: float = DEPRESSION_WIDTH_RAD,
                     forearm_motion: float = 1.0, seed: int = DEFAULT_SEED,
                     mechanism: str = "ellipsoid", offset_m: float = TWO_AXIS_OFFSET_M,
                     skew_rad: float = TWO_AXIS_SKEW_RAD):
    """Simulate a wrist capture like the paper's (Section 3.1) and return it with its truth.

    Parameters
    ----------
    duration_s : float
        Length of the trial, seconds (the paper: 60).
    rate_hz : float
        Sampling rate, hertz (the paper: 60, so 3600 frames).
    radii_m : (3,) array
        Semi-axes of the hand ellipsoid, metres (the paper's 0.110, 0.0773, 0.0614).
    center_m : (3,) array
        Ellipsoid centre in the forearm frame, metres.
    axes : (3, 3) array, optional
        Rotation whose columns are the ellipsoid axes in the forearm frame
        (default :data:`DEFAULT_AXES`).
    flexion_range_rad, deviation_range_rad : (2,) arrays
        (lowest, highest) flexion and deviation, radians; neutral (0) must lie inside.
        Default −70° to +60° flexion, −25° (ulnar) to +15° (radial) deviation.
    crosstalk_rad : float
        Deviation that accompanies flexion and flexion that accompanies deviation, radians.
    noise_m : float
        Measurement noise, standard deviation per coordinate, metres (the paper: 0.2 mm).
    soft_tissue_m : float
        Largest soft-tissue slide of a marker over the bone, metres (0: none).
    dropout_fraction : float
        Share of each marker's frames that are missing (NaN), in ``[0, 1)``.
    dropout_mean_run_s : float
        Mean length of a run of missing frames, seconds.
    depression_depth_m : float
        Depth of the central hollow of the surface, metres (0: a plain ellipsoid).
    depression_width_rad : float
        Angular width (standard deviation) of the hollow, radians.
    forearm_motion : float
        Scale of the forearm's sway in the laboratory (1: about ±17° and ±6 cm; 0: still).
    seed : int
        Seed of every random choice (sway phases, noise, soft tissue, drop-outs).
    mechanism : {"ellipsoid", "two_axis"}
        The hand model: the ellipsoid (default) or the two offset revolute axes of the module
        docstring; ``radii_m`` and the depression belong to the ellipsoid only.
    offset_m : float
        ``two_axis`` only: common perpendicular of the axes, metres (|offset| < 5 cm).
    skew_rad : float
        ``two_axis`` only: how far the axes are from perpendicular, radians (below 30°).

    Returns
    -------
    capture : Capture
        Markers ``q1``, ``q2``, ``q3``, ``p`` in laboratory coordinates, metres.
    truth : CaptureTruth or TwoAxisTruth
        The model behind it, in the forearm frame of eq. (1).

    Examples
    --------
    >>> capture, truth = simulate_capture(duration_s=1.0, seed=1)
    >>> capture.names, capture.n_frames
    (['q1', 'q2', 'q3', 'p'], 60)
    >>> truth.radii
    array([0.11  , 0.0773, 0.0614])
    """
    p = _parameters(dict(locals()))  # the arguments by name, checked
    time = np.arange(p["n_frames"]) / p["rate_hz"]
    p["flexion_rad"], p["deviation_rad"], p["segments"] = _angles(
        time, p["duration_s"], p["flexion_range_rad"], p["deviation_range_rad"], p["crosstalk_rad"])
    if p["mechanism"] == "two_axis":
        kind = TwoAxisTruth
        p |= _two_axis_geometry(p["center"], p["axes"], p["offset_m"], p["skew_rad"])
    else:
        kind = CaptureTruth
        p["depression_center_rad"] = np.array([p["flexion_range_rad"].mean(),
                                               p["deviation_range_rad"].mean()])
    truth = kind(**{f.name: p[f.name] for f in fields(kind) if f.name in p})
    return _capture(truth, p["dropout_mean_run_s"] * p["rate_hz"]), truth


def _capture(truth: _Truth, mean_run: float) -> Capture:
    """The truth's four markers in the laboratory: sway, soft tissue, noise and drop-outs added.

    ``mean_run`` is the mean length of a run of drop-outs, in frames.
    """
    n, rate = truth.n_frames, truth.rate_hz
    time = np.arange(n) / rate
    sway_rng, noise_rng, soft_rng, drop_rng = (np.random.default_rng(s) for s in
                                               np.random.SeedSequence(truth.seed).spawn(4))
    names = ("q1", "q2", "q3", "p")
    local = np.stack([np.broadcast_to(FOREARM_MARKERS_M[m], (n, 3)) for m in names[:3]]
                     + [hand_path(truth)])
    if truth.soft_tissue_m > 0:
        local = local + _soft_tissue(truth, soft_rng, 4)
    rotation, origin = _forearm_pose(time, truth.forearm_motion, sway_rng)
    lab = np.einsum("nij,mnj->mni", rotation, local) + origin
    if truth.noise_m > 0:
        lab = lab + noise_rng.normal(scale=truth.noise_m, size=lab.shape)
    if truth.dropout_fraction > 0:
        for m in range(len(names)):
            lab[m, _dropouts(n, truth.dropout_fraction, mean_run, drop_rng)] = np.nan
    kind = "two-axis " if isinstance(truth, TwoAxisTruth) else ""
    return Capture(time, dict(zip(names, lab, strict=True)), rate, source_units="m",
                   description=f"simulated {kind}wrist capture (wristlib.synth, seed "
                               f"{truth.seed})")


# The scalar parameters of simulate_capture: (name, what it holds, whether 0 is allowed).
_SCALARS = (("crosstalk_rad", "radians", True), ("noise_m", "metres", True),
            ("soft_tissue_m", "metres", True), ("dropout_fraction", "a share of the frames", True),
            ("depression_depth_m", "metres", True), ("depression_width_rad", "radians", False),
            ("forearm_motion", "a scale", True), ("dropout_mean_run_s", "seconds", False))


def _parameters(a: dict) -> dict:
    """The arguments ``a`` of :func:`simulate_capture`, checked, under the truth's field names.

    Also ``n_frames``, ``duration_s`` (of whole frames) and ``forearm_markers``.
    """
    p = _mechanism(a)
    rate = p["rate_hz"] = positive(a["rate_hz"], "rate_hz", "hertz")
    n = p["n_frames"] = int(round(positive(a["duration_s"], "duration_s", "seconds") * rate))
    require(n >= 10, f"duration_s * rate_hz gives {n} frames; at least 10 are needed")
    require(n <= MAX_FRAMES, f"duration_s * rate_hz gives {n:.3g} frames; at most "
                             f"{MAX_FRAMES:.0e} are simulated (4 markers of {n:.3g} frames "
                             f"would take {n * 96 / 1e9:.3g} GB)")
    p["duration_s"] = n / rate
    radii = p["radii"] = _checks.shaped(a["radii_m"], (3,), "radii_m", "three lengths in metres",
                                        leading=0)
    require(np.all(radii > 0), f"radii_m must be three positive lengths in metres, got "
                               f"{a['radii_m']!r}")
    require(np.all(radii <= MAX_RADIUS_M), f"radii_m={tuple(radii.tolist())} m is not a wrist "
            f"(semi-axes of at most {MAX_RADIUS_M} m); did you give millimetres?")
    center = p["center"] = _checks.shaped(a["center_m"], (3,), "center_m", "a point in metres",
                                          leading=0)
    distance = np.linalg.norm(center)
    require(distance <= MAX_CENTER_M, f"center_m={tuple(center.tolist())} m puts the joint "
            f"{distance:.3g} m from the forearm markers; did you give millimetres?")
    axes = _checks.shaped(DEFAULT_AXES if a["axes"] is None else a["axes"], (3, 3), "axes",
                          "a rotation matrix", leading=0)
    p["axes"] = _checks.rotation(axes, "axes", "its columns are the ellipsoid's unit axes")
    p |= {name: positive(a[name], name, what, zero=zero) for name, what, zero in _SCALARS}
    require(p["crosstalk_rad"] <= MAX_CROSSTALK_RAD, f"crosstalk_rad={p['crosstalk_rad']!r} is "
            f"more than {MAX_CROSSTALK_RAD:.3g} rad; did you give degrees?")
    for name in ("noise_m", "soft_tissue_m"):
        require(p[name] < radii.min() / 2, f"{name}={p[name]!r} m is not small against the "
                f"wrist's smallest radius {radii.min()} m; did you give millimetres?")
    fraction = p["dropout_fraction"]
    require(fraction < 1 and int(round(fraction * n)) < n, f"dropout_fraction must be below 1 "
            f"and leave some frames: {a['dropout_fraction']!r} of {n} frames rounds to all of "
            f"them")
    require(p["depression_depth_m"] < radii.min(), f"depression_depth_m "
            f"{p['depression_depth_m']} m must be smaller than the smallest radius "
            f"{radii.min()} m")
    require(p["depression_width_rad"] < np.pi, f"depression_width_rad="
            f"{p['depression_width_rad']!r} is wider than the whole range of motion (pi rad); "
            f"did you give degrees?")
    require(p["forearm_motion"] <= 3, f"forearm_motion {p['forearm_motion']} is beyond 3 times "
                                      f"a natural sway; the forearm would turn over")
    for name in ("flexion_range_rad", "deviation_range_rad"):
        pair = p[name] = np.asarray(a[name], dtype=float).reshape(-1)
        require(pair.size == 2 and -np.pi / 2 < pair[0] < 0 < pair[1] < np.pi / 2,
                f"{name} must be (lowest, highest) radians with -pi/2 < lowest < 0 < highest < "
                f"pi/2 (neutral inside), got {a[name]!r}")
    p["seed"] = _checks.count(a["seed"], "seed", "a non-negative integer")
    p["forearm_markers"] = {m: np.asarray(xyz, float) for m, xyz in FOREARM_MARKERS_M.items()}
    return p


def _mechanism(a: dict) -> dict:
    """The mechanism's canonical name and offset and skew; the other one's parameters refused."""
    name = a["mechanism"].replace("-", "_") if isinstance(a["mechanism"], str) else a["mechanism"]
    require(name in MECHANISMS, f"mechanism must be one of {', '.join(MECHANISMS)} (or "
                                f"two-axis), got {a['mechanism']!r}")
    out = {"mechanism": name}
    if name == "ellipsoid":
        require(a["offset_m"] == TWO_AXIS_OFFSET_M and a["skew_rad"] == TWO_AXIS_SKEW_RAD,
                "offset_m and skew_rad describe the two-axis wrist; pass mechanism='two_axis' "
                "to use them")
        return out
    require(np.allclose(np.asarray(a["radii_m"], float), PAPER_RADII_M)
            and a["depression_depth_m"] == 0, "radii_m and depression_depth_m describe the "
            "ellipsoid; the two-axis wrist is set by offset_m and skew_rad")
    for label, bound in (("offset_m", 0.05), ("skew_rad", np.pi / 6)):
        out[label] = _checks.number(a[label], label, "SI units")
        require(abs(out[label]) < bound, f"{label} must be a finite number of magnitude below "
                f"{bound:.3g} (SI units), got {a[label]!r}; did you give millimetres or degrees?")
    return out


def save_truth(path, truth: CaptureTruth | TwoAxisTruth) -> Path:
    """Write the truth as JSON (arrays as lists, SI units); returns the path."""
    require(isinstance(truth, _Truth), f"save_truth needs the CaptureTruth of simulate_capture; "
                                       f"got {type(truth).__name__}")
    path = Path(path)
    # One field per line, each value compact: readable at the top, short for the long arrays.
    items = [f"  {json.dumps(key)}: {json.dumps(value)}" for key, value in truth.to_dict().items()]
    path.write_text("{\n" + ",\n".join(items) + "\n}\n", encoding="utf-8")
    return path


def _read_json(path, what: str, hint: str = ""):
    """The JSON in ``path``, or a FileFormatError that says why not.

    ``what`` the file is, ``hint`` what to do when it is missing (e.g. the command that makes
    it), for the message.
    """
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileFormatError(f"no {what} at {path}{hint}") from None
    except IsADirectoryError:
        raise FileFormatError(f"{path} is a folder, not a {what}") from None
    except UnicodeDecodeError as err:
        raise FileFormatError(f"{path} is not UTF-8 text (a {what} is JSON): {err}") from None
    except json.JSONDecodeError as err:
        raise FileFormatError(f"{path} is not JSON: {err}") from None


def load_truth(path) -> CaptureTruth | TwoAxisTruth:
    """Read a truth written by :func:`save_truth` (e.g. ``data/wrist_capture_truth.json``).

    A file with ``"mechanism": "two_axis"`` gives a :class:`TwoAxisTruth`; one without a
    ``mechanism`` key (the book's first capture) a :class:`CaptureTruth`.

    Raises
    ------
    FileFormatError
        No such file, not UTF-8 JSON, or a field missing or malformed (the message names it).
    """
    data = _read_json(path, "truth file")
    two_axis = isinstance(data, dict) and data.get("mechanism", "ellipsoid") == "two_axis"
    try:
        return (TwoAxisTruth if two_axis else CaptureTruth).from_dict(data)
    except WristlibError as err:
        raise FileFormatError(f"{path}: {err}") from None
