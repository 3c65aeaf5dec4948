"""An OpenSim 4 model of a fitted wrist: forearm, hand and OpenSim's ``EllipsoidJoint``.

The model has two bodies. ``forearm`` hangs from ground on a ``FreeJoint``; its body frame is
the forearm frame of eq. (1) (origin ``q1``, ``x'`` towards ``q2``, ``y'`` the normal of the
marker plane), in which the ellipsoid was fitted, so the fit goes into the model unchanged.
``hand`` hangs from the forearm on OpenSim's ``EllipsoidJoint``: Simbody's ellipsoid mobilizer
``R = Rx(q1) Ry(q2) Rz(q3)``, ``p = diag(radii) R e_z`` (wristlib's
:class:`~wristlib.joints.SimbodyEllipsoidJoint`, checked against OpenSim to 1e-12), with its
parent frame at the ellipsoid's centre along its axes. The hand marker sits at the hand's
origin, which is the child origin ``p``: the point that moves on the fitted ellipsoid.

Two choices make this the paper's joint:

* **the third rotation is locked** (at 0). ``q3`` spins the hand about its own z axis, and
  ``p = diag(radii) Rx(q1) Ry(q2) Rz(q3) e_z`` does not depend on it: it moves neither the
  child origin nor the hand marker there, so a capture with one hand marker cannot see it, and
  the paper's ellipsoid joint has two degrees of freedom. Of the three coordinates it is the
  only one that leaves the origin where it is.
* **which ellipsoid axis is which joint axis.** The parametrisation has its poles (gimbal
  lock: ``∂p/∂q1 = 0``) where ``cos q2 = 0``, i.e. where the child origin is on the joint
  frame's ±x axis. The joint frame's z axis is therefore the ellipsoid axis the hand points
  along on average (the hand's rest, ``q = 0``), and its x axis the remaining axis the hand
  comes least close to (for a wrist: radial–ulnar deviation, tens of degrees, rather than
  flexion–extension, which reaches about 70°). :func:`joint_axes` makes that choice.

Masses and inertias are **placeholders** (:data:`PLACEHOLDER_BODIES`): the capture says
nothing about them, and OpenSim needs positive masses and valid inertias to build the system.
Scale or replace them before any dynamic analysis; kinematics (inverse kinematics, the
marker errors) do not depend on them.

:func:`write_trc` writes the capture as a TRC in OpenSim's conventions (tab-separated, in
millimetres, frames from 1, a missing marker ``NaN``) in the capture's laboratory axes:
the model's ground is the laboratory, and the free joint places the forearm wherever it is.
"""

from __future__ import annotations

import contextlib
import os
import sys
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from . import lie
from ._checks import require
from .capture import Capture, forearm_frame, write_capture
from .errors import FileFormatError, WristlibError
from .fit import Ellipsoid
from .joints import SimbodyEllipsoidJoint

__all__ = ["LockedSpinEllipsoidJoint", "PLACEHOLDER_BODIES", "FOREARM_COORDINATES",
           "WRIST_COORDINATES", "WristModel", "joint_axes", "forearm_markers", "wrist_model",
           "xyz_angles", "xyz_rotation", "forearm_pose", "osim_xml", "write_osim", "write_trc",
           "IK_LEVEL_RATIO", "ik_weights", "read_motion", "opensim_ik"]

#: OpenSim 4.x file version written (4.0's document format, read by every 4.x).
OSIM_DOCUMENT_VERSION = "40000"
#: Placeholder mass (kg) and principal moments of inertia (kg m²) about the body origin,
#: a solid sphere of 5 cm (forearm) and 3 cm (hand) radius: values OpenSim accepts, not
#: estimates of the subject's segments.
PLACEHOLDER_BODIES = MappingProxyType({
    "forearm": (1.0, (1.0e-3, 1.0e-3, 1.0e-3)),
    "hand": (0.4, (1.44e-4, 1.44e-4, 1.44e-4)),
})
#: Coordinates of the forearm's FreeJoint: body-fixed x-y-z rotations, then translations in
#: ground (OpenSim's order).
FOREARM_COORDINATES = ("forearm_rx", "forearm_ry", "forearm_rz",
                       "forearm_tx", "forearm_ty", "forearm_tz")
#: Coordinates of the EllipsoidJoint, ``Rx(q1) Ry(q2) Rz(q3)``; the last is locked.
WRIST_COORDINATES = ("wrist_rx", "wrist_ry", "wrist_rz")
# Characters OpenSim refuses in a component name (they separate or glob component paths).
_BAD_NAME_CHARACTERS = "/\\*+ \t\n"


class LockedSpinEllipsoidJoint(SimbodyEllipsoidJoint):
    """OpenSim's EllipsoidJoint with its third rotation locked at 0: the model's wrist, 2 DOF.

    ``G(q1, q2)`` is :class:`~wristlib.joints.SimbodyEllipsoidJoint`'s ``G(q1, q2, 0)``; the
    child origin is the same as for any ``q3``, and ``S`` keeps the first two columns.
    """

    dof = 2

    def _local(self, q):
        q3 = np.concatenate([q, np.zeros(q.shape[:-1] + (1,))], axis=-1)
        R, p, dR, dp = super()._local(q3)
        return R, p, dR[..., :2, :, :], dp[..., :2, :]


@dataclass(frozen=True)
class WristModel:
    """The numbers an ``.osim`` file of a fitted wrist holds, in the forearm frame of eq. (1).

    Attributes
    ----------
    radii : ndarray, shape (3,)
        Semi-axes along the joint frame's x, y, z (m): the fitted radii, reordered.
    joint_frame : ndarray, shape (4, 4)
        Pose of the EllipsoidJoint's parent frame in the forearm frame: the ellipsoid's
        centre and (reordered, right-handed) axes; the ``G0`` of eq. (19).
    markers : mapping of str to ndarray (3,)
        The forearm markers in the forearm body (m), under the capture's names.
    hand : str
        Name of the hand marker, at the hand's origin.
    forearm_default : ndarray, shape (6,)
        The FreeJoint's default coordinates: the forearm pose of the first valid frame.
    """

    radii: np.ndarray
    joint_frame: np.ndarray
    markers: Mapping[str, np.ndarray]
    hand: str
    forearm_default: np.ndarray = field(default_factory=lambda: np.zeros(6))

    def joint(self) -> LockedSpinEllipsoidJoint:
        """wristlib's twin of the model's wrist (``G0`` = :attr:`joint_frame`), 2 DOF."""
        return LockedSpinEllipsoidJoint(self.radii, G0=self.joint_frame)

    def hand_in_ground(self, forearm_q, wrist_q) -> np.ndarray:
        """The hand marker in ground for FreeJoint coordinates (…, 6) and wrist (…, 2), m."""
        local = self.joint().position(wrist_q)
        G = forearm_pose(forearm_q)
        return np.einsum("...ij,...j->...i", G[..., :3, :3], local) + G[..., :3, 3]


def xyz_rotation(angles) -> np.ndarray:
    """``Rx(a) Ry(b) Rz(c)``, OpenSim's body-fixed x-y-z sequence, shape (..., 3, 3)."""
    angles = np.asarray(angles, dtype=float)
    x, y, z = np.eye(3)
    return (lie.exp_so3(x, angles[..., 0]) @ lie.exp_so3(y, angles[..., 1])
            @ lie.exp_so3(z, angles[..., 2]))


def xyz_angles(R) -> np.ndarray:
    """Body-fixed x-y-z angles ``(a, b, c)`` with ``Rx(a) Ry(b) Rz(c) = R``, shape (..., 3).

    ``R[0, 2] = sin b``, ``R[1, 2] / R[2, 2] = -tan a``, ``R[0, 1] / R[0, 0] = -tan c``;
    ``b`` in [-π/2, π/2].
    """
    R = np.asarray(R, dtype=float)
    b = np.arcsin(np.clip(R[..., 0, 2], -1.0, 1.0))
    a = np.arctan2(-R[..., 1, 2], R[..., 2, 2])
    c = np.arctan2(-R[..., 0, 1], R[..., 0, 0])
    return np.stack([a, b, c], axis=-1)


def forearm_pose(forearm_q) -> np.ndarray:
    """The forearm's pose in ground for FreeJoint coordinates (…, 6), shape (…, 4, 4)."""
    q = np.asarray(forearm_q, dtype=float)
    return lie._se3(xyz_rotation(q[..., :3]), q[..., 3:])


def joint_axes(ellipsoid: Ellipsoid, points) -> tuple[np.ndarray, np.ndarray]:
    """Radii and axes of the joint frame: z where the hand points, x where it goes least.

    Parameters
    ----------
    ellipsoid : Ellipsoid
        The fitted joint surface in the forearm frame.
    points : array_like, shape (n, 3)
        The hand marker in the forearm frame (m); NaN rows are skipped.

    Returns
    -------
    radii : ndarray, shape (3,)
        The fitted radii in the joint frame's x, y, z order.
    axes : ndarray, shape (3, 3)
        Columns: the joint frame's x, y, z in the forearm frame; a rotation (det +1).
    """
    pts = np.asarray(points, dtype=float)
    pts = pts[np.isfinite(pts).all(axis=1)]
    # the hand's directions on the unit sphere that the ellipsoid's scaling maps to it
    d = (pts - ellipsoid.center) @ ellipsoid.axes / ellipsoid.radii
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    mean = d.mean(axis=0)
    k = int(np.argmax(np.abs(mean)))
    # x: of the two other axes, the one the hand comes least close to (the first on a tie)
    i, j = sorted((i for i in range(3) if i != k), key=lambda j: float(np.max(np.abs(d[:, j]))))
    x, z = ellipsoid.axes[:, i], np.sign(mean[k]) * ellipsoid.axes[:, k]
    return ellipsoid.radii[[i, j, k]], np.column_stack([x, np.cross(z, x), z])


def forearm_markers(capture: Capture, forearm: Sequence[str]) -> dict[str, np.ndarray]:
    """The forearm markers in the forearm frame of eq. (1), averaged over the valid frames.

    The three markers are rigid only up to noise and skin motion; a body in OpenSim carries
    each at one place, and the mean is the least-squares one. By eq. (1) ``q1`` is at the
    origin, ``q2`` on ``x'`` and ``q3`` in the ``x'z'`` plane in every frame, so in the mean.
    """
    return _forearm(capture, forearm)[0]


def _forearm(capture: Capture, forearm: Sequence[str]) -> tuple[dict, np.ndarray]:
    """:func:`forearm_markers` and the forearm's pose (FreeJoint coordinates) in the first
    frame where the forearm frame is defined."""
    names = [capture.resolve(name) for name in forearm]
    q = [capture.marker(name) for name in names]
    R, origin = forearm_frame(*q)
    local = [np.einsum("nij,nj->ni", R, qi - origin) for qi in q]
    valid = np.all([np.isfinite(p).all(axis=1) for p in local], axis=0)
    require(np.any(valid), "no frame has the three forearm markers and a defined forearm frame, "
                           "so they cannot be placed on the forearm body")
    first = np.flatnonzero(valid)[0]
    # eq. (1)'s R has the forearm axes as rows: its transpose is the forearm's orientation
    pose = np.concatenate([xyz_angles(R[first].T), origin[first]])
    return {name: p[valid].mean(axis=0) for name, p in zip(names, local, strict=True)}, pose


def _check_name(name: str) -> None:
    require(isinstance(name, str) and name and not any(c in name for c in _BAD_NAME_CHARACTERS),
            f"marker name {name!r} cannot name an OpenSim marker: it must be non-empty and free "
            f"of spaces and of / \\ * +")


def wrist_model(ellipsoid: Ellipsoid, capture: Capture, points,
                forearm: Sequence[str] = ("q1", "q2", "q3"), hand: str = "p") -> WristModel:
    """The OpenSim model of a fit: joint frame, radii and markers (see the module notes).

    Parameters
    ----------
    ellipsoid : Ellipsoid
        The fitted joint surface, in the forearm frame of eq. (1).
    capture : Capture
        The capture that was fitted (for the forearm markers and the first pose).
    points : array_like, shape (n, 3)
        The hand marker in the forearm frame (m), NaN where not valid.
    forearm, hand : marker names (or unique suffixes) playing q1, q2, q3 and p.
    """
    require(isinstance(ellipsoid, Ellipsoid), f"ellipsoid must be a fitted Ellipsoid; got "
                                              f"{type(ellipsoid).__name__}")
    require(isinstance(capture, Capture), f"capture must be a Capture; got "
                                          f"{type(capture).__name__}")
    try:
        markers, default = _forearm(capture, forearm)
        hand_name = capture.resolve(hand)
    except WristlibError as err:  # kept a MarkerNotFoundError when it is one
        raise type(err)(f"cannot place the markers on the model: {err}") from None
    for name in (*markers, hand_name):
        _check_name(name)
    radii, axes = joint_axes(ellipsoid, points)
    G0 = lie._se3(axes, ellipsoid.center)
    for array in (radii, G0, default):
        array.flags.writeable = False
    return WristModel(radii=radii, joint_frame=G0, markers=MappingProxyType(markers),
                      hand=hand_name, forearm_default=default)


# ---------------------------------------------------------------------------------------------
# the .osim document


def _vec(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _sub(parent: ET.Element, tag: str, name: str | None = None, **leaves: str) -> ET.Element:
    """A child ``tag`` of ``parent`` (``name`` its attribute) with a text child per keyword."""
    element = ET.SubElement(parent, tag, {} if name is None else {"name": name})
    for leaf, text in leaves.items():
        ET.SubElement(element, leaf).text = text
    return element


def _coordinates(joint: ET.Element, names, defaults, locked=()) -> None:
    coords = _sub(joint, "coordinates")
    for name, default in zip(names, defaults, strict=True):
        rotational = not name.startswith("forearm_t")
        _sub(coords, "Coordinate", name, default_value=repr(float(default)),
             range="-3.1415926535897931 3.1415926535897931" if rotational else "-10 10",
             clamped="false", locked="true" if name in locked else "false")


def _joints(model_el: ET.Element, model: WristModel) -> None:
    joints = _sub(_sub(model_el, "JointSet", "jointset"), "objects")
    free = _sub(joints, "FreeJoint", "forearm_free", socket_parent_frame="/ground",
                socket_child_frame="/bodyset/forearm")
    _coordinates(free, FOREARM_COORDINATES, model.forearm_default)
    wrist = _sub(joints, "EllipsoidJoint", "wrist", socket_parent_frame="forearm_offset",
                 socket_child_frame="hand_offset")
    _coordinates(wrist, WRIST_COORDINATES, np.zeros(3), locked=WRIST_COORDINATES[2:])
    frames = _sub(wrist, "frames")
    for name, body, G in (("forearm_offset", "forearm", model.joint_frame),
                          ("hand_offset", "hand", np.eye(4))):
        _sub(frames, "PhysicalOffsetFrame", name, socket_parent=f"/bodyset/{body}",
             translation=_vec(G[:3, 3]), orientation=_vec(xyz_angles(G[:3, :3])))
    ET.SubElement(wrist, "radii_x_y_z").text = _vec(model.radii)


def osim_xml(model: WristModel) -> str:
    """The ``.osim`` document (OpenSim 4) of a :class:`WristModel`, as text."""
    require(isinstance(model, WristModel), f"model must be a WristModel (wrist_model()); got "
                                           f"{type(model).__name__}")
    document = ET.Element("OpenSimDocument", Version=OSIM_DOCUMENT_VERSION)
    model_el = _sub(document, "Model", "wrist",
                    credits="written by wristlib from an ellipsoid fit",
                    notes="Masses and inertias are placeholders, not estimates. The wrist is "
                          "OpenSim's EllipsoidJoint with the fitted radii; its third rotation "
                          "(wrist_rz, a spin of the hand about its own axis that does not move "
                          "the hand marker) is locked.",
                    length_units="meters", force_units="N", gravity="0 -9.8066499999999994 0")
    bodies = _sub(_sub(model_el, "BodySet", "bodyset"), "objects")
    for body, (mass, moments) in PLACEHOLDER_BODIES.items():
        _sub(bodies, "Body", body, mass=repr(mass), mass_center="0 0 0",
             inertia=_vec(moments) + " 0 0 0")
    _joints(model_el, model)
    markers = _sub(_sub(model_el, "MarkerSet", "markerset"), "objects")
    placed = [(name, "forearm", p) for name, p in model.markers.items()]
    for name, body, location in placed + [(model.hand, "hand", np.zeros(3))]:
        _sub(markers, "Marker", name, socket_parent_frame=f"/bodyset/{body}",
             location=_vec(location), fixed="true")
    ET.indent(document, space="\t")
    return '<?xml version="1.0" encoding="UTF-8" ?>\n' + ET.tostring(document, "unicode") + "\n"


def _output(path, suffix: str, kind: str, what: str) -> Path:
    """``path`` as a Path if it ends in ``suffix`` and its folder exists."""
    path = Path(path)
    require(path.suffix.lower() == suffix, f"{kind} ends in {suffix}; got {path.name!r}")
    require(path.parent.is_dir(), f"cannot write {what}: the folder {path.parent} does not exist")
    return path


def write_osim(path, model: WristModel) -> Path:
    """Write :func:`osim_xml` to ``path`` (``.osim``); returns the path."""
    path = _output(path, ".osim", "an OpenSim model file", "the model")
    path.write_text(osim_xml(model), encoding="utf-8")
    return path


def write_trc(path, capture: Capture) -> Path:
    """Write the capture as OpenSim reads a TRC: tab-separated, mm, a drop-out ``NaN``,
    under marker names OpenSim accepts."""
    path = _output(path, ".trc", "a TRC file", "the TRC")
    for name in capture.names:
        _check_name(name)
    write_capture(path, capture, units="mm")
    return path


# ---------------------------------------------------------------------------------------------
# OpenSim's inverse kinematics on the model, weighted to match eq. (1) + ik.track

#: Ratio of the weights of successive markers in :func:`ik_weights`.
IK_LEVEL_RATIO = 1e-2


def ik_weights(model: WristModel, ratio: float = IK_LEVEL_RATIO) -> dict[str, float]:
    """Marker weights under which OpenSim's IK solves the problem of eq. (1) + ``ik.track``.

    OpenSim minimises ``Σ w_i |marker_i(model) − marker_i(capture)|²`` over all coordinates
    at once. eq. (1) instead *constructs* the forearm frame — origin on ``q1``, ``x'`` through
    ``q2``, ``q3`` in the ``x'z'`` plane — and only then places the hand. Weights falling by
    ``ratio`` from one marker to the next (``q1`` ratio⁻², ``q2`` ratio⁻¹, ``q3`` 1, the hand
    ratio) make the least-squares problem that construction in the
    limit ``ratio → 0``: each marker fixes what the ones before it leave free. For a finite
    ratio the forearm moves off the eq. (1) frame by about ``ratio`` times a marker residual
    (see ``tests/test_osim.py`` for the bound).
    """
    names = [*model.markers, model.hand]
    return {name: ratio ** (k - 2) for k, name in enumerate(names)}


def read_motion(path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Time (n,) and coordinates (radians, metres) of an OpenSim ``.mot`` motion file."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    stripped = [line.strip() for line in lines]
    require("endheader" in stripped, f"{path}: no 'endheader' line, so not an OpenSim motion "
                                     "file", FileFormatError)
    end = stripped.index("endheader")
    degrees = any(line.replace(" ", "") == "inDegrees=yes" for line in lines[:end])
    labels = lines[end + 1].split("\t")
    table = np.loadtxt(lines[end + 2:], ndmin=2)
    columns = {label.strip(): table[:, k] for k, label in enumerate(labels)}
    time = columns.pop("time")
    # With inDegrees=yes the rotational coordinates are in degrees; translations are metres.
    rotational = {*FOREARM_COORDINATES[:3], *WRIST_COORDINATES} & set(columns) if degrees else ()
    columns |= {name: np.radians(columns[name]) for name in rotational}
    return time, columns


@contextlib.contextmanager
def _quiet_stdout():
    """Send what C++ code writes to file descriptor 1 to the null device while inside."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def opensim_ik(osim_path, trc_path, model: WristModel, start: float, end: float, folder,
               accuracy: float = 1e-12):
    """Run OpenSim's ``InverseKinematicsTool`` with :func:`ik_weights`; needs ``opensim``.

    Parameters
    ----------
    osim_path, trc_path : paths of the files :func:`write_osim` and :func:`write_trc` wrote.
    model : WristModel
        The model written to ``osim_path`` (for the marker names).
    start, end : float
        Time range (s) of the frames solved.
    folder : path
        Where OpenSim writes its motion and its results (an existing folder).
    accuracy : float
        The tool's convergence accuracy. OpenSim's default, 1e-5, stops while the hand,
        weighted 10⁻⁶ of ``q1``, is still far from its closest point.

    Returns
    -------
    time : ndarray (n,)
    forearm_q : ndarray (n, 6)
        FreeJoint coordinates (rad, m), as :func:`forearm_pose` takes them.
    wrist_q : ndarray (n, 2)
        ``wrist_rx``, ``wrist_ry`` (rad).
    """
    try:
        import opensim
    except ImportError as err:
        raise WristlibError(f"OpenSim's Python package is needed to run its IK ({err}); "
                            f"pip install opensim") from None
    folder = Path(folder)
    tool = opensim.InverseKinematicsTool()
    osim_model = opensim.Model(str(osim_path))
    osim_model.initSystem()
    tool.setModel(osim_model)
    tool.setMarkerDataFileName(str(trc_path))
    for name, weight in ik_weights(model).items():
        task = opensim.IKMarkerTask()
        task.setName(name)
        task.setWeight(weight)
        tool.getIKTaskSet().cloneAndAppend(task)
    tool.set_accuracy(accuracy)
    tool.setStartTime(start)
    tool.setEndTime(end)
    tool.setResultsDir(str(folder / "results"))
    motion = folder / "ik.mot"
    tool.setOutputMotionFileName(str(motion))
    # OpenSim logs every frame (and opens opensim.log in the working folder) at level Info,
    # and prints a summary of the model to the process's standard output whatever the level
    level = opensim.Logger.getLevelString()
    opensim.Logger.setLevelString("Warn")
    try:
        with _quiet_stdout():
            ok = tool.run()
    finally:
        opensim.Logger.setLevelString(level)
    require(ok, "OpenSim's InverseKinematicsTool reported a failure")
    time, columns = read_motion(motion)
    forearm_q = np.column_stack([columns[name] for name in FOREARM_COORDINATES])
    wrist_q = np.column_stack([columns[name] for name in WRIST_COORDINATES[:2]])
    return time, forearm_q, wrist_q
