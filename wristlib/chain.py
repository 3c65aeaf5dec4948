"""Velocities of links and joints: the twist of eq. (24) and its recursion, eqs. (25)–(28).

A link's velocity is its *body twist* ``v = (T⁻¹ Ṫ)^∨ = (ω, v)`` (eq. 24; the paper prints
``T⁻¹T̂``, but the derivative ``Ṫ`` is meant): the angular and linear velocity of the link
expressed in the link's own frame. Putting ``T_i = T_{i-1} G_i`` (eq. 8) into it gives

    v̂_i = G_i⁻¹ v̂_{i-1} G_i + G_i⁻¹ Ġ_i                                  (eq. 25)
    v_i = Ad_{G_i⁻¹} v_{i-1} + u_i,   u_i = S_i(q) q̇                       (eqs. 26–28)

the parent's twist carried into the child's frame plus the joint's own twist. For the wrist
the chain is forearm → hand with one joint: the forearm's twist in the laboratory (from the
capture) and the wrist joint's ``S(q) q̇`` give the hand's.

Functions are vectorised over leading axes (frames): poses ``(..., 4, 4)``, twists
``(..., 6)`` ordered (ω, v).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wristlib import _checks, lie
from wristlib.errors import WristlibError

__all__ = [
    "ChainState",
    "body_twist",
    "body_twist_trajectory",
    "transport",
    "joint_twist",
    "child_twist",
    "chain_kinematics",
    "screw_axis",
]


#: What :func:`wristlib._checks.joint` asks of a joint here.
_JOINT = ("dof", "G", "S")


def _entries(x, name: str) -> tuple:
    """``x`` (one entry per joint) as a tuple; a generator is read once."""
    _checks.require(hasattr(x, "__iter__") and not isinstance(x, str | bytes | dict),
                    f"{name} must be a sequence with one entry per joint (a list of one for a "
                    f"single joint); got {type(x).__name__}.")
    return tuple(x)


def body_twist(T, T_dot) -> np.ndarray:
    """The body twist of eq. (24): ``v = (T⁻¹ Ṫ)^∨ = (ω, v)``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Poses (eq. 9).
    T_dot : array_like, shape (..., 4, 4)
        Their time derivatives (last row zero).

    Returns
    -------
    ndarray, shape (..., 6)
        ``ω`` (rad/s) and ``v`` (m/s) in the link's own frame: ``v`` is the velocity of the
        link's origin, ``ω`` its angular velocity, both resolved along the link's axes.

    Raises
    ------
    WristlibError
        If ``T⁻¹Ṫ`` is not in se(3), i.e. ``T_dot`` is not the derivative of a rigid motion.

    Examples
    --------
    A link at x = 1 m turning about the parent's z axis at 1 rad/s: in its own frame it turns
    about z and moves along y at 1 m/s.

    >>> import numpy as np
    >>> T = np.eye(4); T[0, 3] = 1.0
    >>> T_dot = np.zeros((4, 4)); T_dot[0, 1], T_dot[1, 0], T_dot[1, 3] = -1.0, 1.0, 1.0
    >>> body_twist(T, T_dot)
    array([0., 0., 1., 0., 1., 0.])
    """
    T = lie._checked_pose(T, name="T")
    Td = _checks.shaped(T_dot, (4, 4), "T_dot", "pose derivatives")
    _checks.broadcast(T=T.shape[:-2], T_dot=Td.shape[:-2])
    try:
        return lie.twist_vee(lie._inv_se3(T) @ Td, atol=1e-6)
    except WristlibError as err:
        raise WristlibError(f"T⁻¹ Ṫ is not a twist, so T_dot is not the derivative of a rigid "
                            f"motion T: {err}") from None


def body_twist_trajectory(T, time) -> np.ndarray:
    """Eq. (24) along a sampled pose trajectory: the body twist at every sample.

    Inside the trajectory ``v_k = log(T_{k-1}⁻¹ T_{k+1}) / (t_{k+1} − t_{k-1})``, a central
    difference on the group: exact for a motion of constant body twist, second order in the
    step otherwise for equally spaced samples (the commutator terms of the
    Baker–Campbell–Hausdorff series cancel to that order; on uneven steps the difference is
    first order, as on the line). The first and last samples use the one-sided
    ``log(T_k⁻¹ T_{k±1})``, first order.

    Parameters
    ----------
    T : array_like, shape (n, 4, 4)
        Poses in time order, ``n >= 2``. Consecutive poses must differ by less than half a turn.
    time : array_like, shape (n,)
        Strictly increasing sample times (s).

    Returns
    -------
    ndarray, shape (n, 6)
        Body twists (ω, v) in rad/s and m/s.
    """
    T = lie._checked_pose(T, name="T")
    _checks.require(T.ndim == 3 and len(T) >= 2, f"T must be a trajectory of shape (n, 4, 4) "
                    f"with n >= 2; got {T.shape}.")
    t = _checks.shaped(time, (len(T),), "time", "sample times, one time per pose", leading=0)
    dt = np.diff(t)
    _checks.require(np.all(dt > 0), f"time must increase strictly; it does not at sample "
                    f"{int(np.argmax(dt <= 0)) + 1}.")
    inv = lie._inv_se3(T)
    out = np.empty((len(T), 6))
    out[0] = lie._log_se3(inv[0] @ T[1]) / dt[0]
    out[-1] = -lie._log_se3(inv[-1] @ T[-2]) / dt[-1]
    out[1:-1] = lie._log_se3(inv[:-2] @ T[2:]) / (t[2:] - t[:-2])[:, None]  # none for n = 2
    return out


def transport(G, twist) -> np.ndarray:
    """The parent's twist seen from the child, the first term of eq. (25): ``(G⁻¹ v̂ G)^∨``.

    Computed as ``Ad_{G⁻¹} v`` (:func:`wristlib.lie.adjoint`), which equals the conjugation
    of the 4x4 twist matrix without forming it.

    Parameters
    ----------
    G : array_like, shape (..., 4, 4)
        The joint's pose, child in parent (eq. 8).
    twist : array_like, shape (..., 6)
        The parent's body twist (ω, v).

    Returns
    -------
    ndarray, shape (..., 6)
        The same motion as a twist in the child's frame, ``ⁱv_{i-1}`` of eq. (26).

    Examples
    --------
    The parent turning about its z axis at 1 rad/s, seen from a child 1 m along x:

    >>> import numpy as np
    >>> G = np.eye(4); G[0, 3] = 1.0
    >>> transport(G, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    array([0., 0., 1., 0., 1., 0.])
    """
    G = lie._checked_pose(G)
    v = _checks.shaped(twist, (6,), "twist", "twists (ω, v)")
    _checks.broadcast(G=G.shape[:-2], twist=v.shape[:-1])
    return _transport(G, v)


def _transport(G: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The kernel of :func:`transport`: ``Ad_{G⁻¹} v`` for checked poses and twists."""
    return (lie._adjoint(lie._inv_se3(G)) @ v[..., None])[..., 0]


def joint_twist(joint, q, q_dot) -> np.ndarray:
    """The joint's own twist, eqs. (27)–(28): ``u = (G⁻¹ Ġ)^∨ = S(q) q̇``.

    Parameters
    ----------
    joint : Joint
        A joint of :mod:`wristlib.joints`.
    q : array_like, shape (..., dof)
        Joint coordinates (rad).
    q_dot : array_like, shape (..., dof)
        Their rates (rad/s). Eq. (28) prints ``θ̇``; it is ``q̇``.

    Returns
    -------
    ndarray, shape (..., 6)
        The child's body twist relative to the parent, in the child's frame.

    Examples
    --------
    A hinge turning at 2 rad/s turns its child about z at 2 rad/s:

    >>> from wristlib.joints import HingeJoint
    >>> joint_twist(HingeJoint(), [0.3], [2.0]) + 0.0
    array([0., 0., 2., 0., 0., 0.])
    """
    dof = _checks.joint(joint, "joint", _JOINT)
    qd = _checks.shaped(q_dot, (dof,), "q_dot", f"rates of the {dof} joint variable(s)")
    S = np.asarray(joint.S(q), dtype=float)
    _checks.broadcast(q_dot=qd.shape[:-1], **{"S(q)": S.shape[:-2]})
    return (S @ qd[..., None])[..., 0]


def child_twist(parent_twist, joint, q, q_dot) -> np.ndarray:
    """One step of the recursion, eq. (26): ``v_i = Ad_{G_i⁻¹} v_{i-1} + S_i(q) q̇``.

    Parameters
    ----------
    parent_twist : array_like, shape (..., 6)
        The parent link's body twist (ω, v).
    joint : Joint
    q, q_dot : array_like, shape (..., dof)

    Returns
    -------
    ndarray, shape (..., 6)
        The child link's body twist.

    Examples
    --------
    A still forearm and a circle joint of radius 0.1 m turning at 1 rad/s: the child turns
    about z and its origin moves along its y axis at 0.1 m/s.

    >>> from wristlib.joints import CircleJoint
    >>> child_twist([0.0] * 6, CircleJoint(0.1), [0.0], [1.0]).round(12) + 0.0
    array([0. , 0. , 1. , 0. , 0.1, 0. ])
    """
    return transport(joint.G(q), parent_twist) + joint_twist(joint, q, q_dot)


def screw_axis(twist, *, tiny: float = 1e-12):
    """The instantaneous screw axis of a twist (Murray, Li and Sastry, 1994, §2.3).

    A twist ``(ω, v)`` with ``ω ≠ 0`` is a turn about an axis of direction ``ω/|ω|`` through
    the point ``c = ω × v / |ω|²`` plus a slide along it at ``h |ω|``, pitch ``h = ω·v / |ω|²``.
    For a column of ``S(q)`` of eq. (29), in the child's frame, ``c`` says about which point the
    child turns as that joint variable changes, and ``|c|`` how far that axis is from the child
    origin — the radius of its instantaneous motion.

    Parameters
    ----------
    twist : array_like, shape (..., 6)
        (ω, v).
    tiny : float
        ``|ω|`` below which the twist counts as a pure translation (axis at infinity).

    Returns
    -------
    direction : ndarray, shape (..., 3)
        Unit axis direction (NaN for a pure translation).
    point : ndarray, shape (..., 3)
        The point of the axis nearest the frame's origin (NaN for a pure translation).
    pitch : ndarray, shape (...)
        Metres per radian (``inf`` for a pure translation).
    """
    x = _checks.shaped(twist, (6,), "twist", "twists (ω, v)")
    # NaN would make every twist a pure translation
    tiny = _checks.positive(tiny, "tiny", "the |ω| in rad/s below which a twist counts as a pure "
                            "translation", zero=True)
    w, v = x[..., :3], x[..., 3:]
    w2 = np.sum(w * w, axis=-1)
    turning = w2 > tiny**2
    safe = np.where(turning, w2, 1.0)[..., None]
    direction = np.where(turning[..., None], w / np.sqrt(safe), np.nan)
    point = np.where(turning[..., None], np.cross(w, v) / safe, np.nan)
    pitch = np.where(turning, np.sum(w * v, axis=-1) / safe[..., 0], np.inf)
    return direction, point, pitch


@dataclass(frozen=True)
class ChainState:
    """Poses and body twists of the links of a serial chain, base first.

    Attributes
    ----------
    poses : tuple of ndarray, each shape (..., 4, 4)
        ``T_0`` (the base) to ``T_k``, by eq. (8).
    twists : tuple of ndarray, each shape (..., 6)
        Their body twists ``v_0`` to ``v_k``, by eq. (26).
    """

    poses: tuple[np.ndarray, ...]
    twists: tuple[np.ndarray, ...]


def chain_kinematics(base_pose, base_twist, joints: Sequence, q: Sequence,
                     q_dot: Sequence) -> ChainState:
    """Poses (eq. 8) and body twists (eq. 26) of a serial chain, link by link.

    For the wrist: ``base_pose`` and ``base_twist`` are the forearm's pose in the laboratory
    and its body twist, ``joints = [wrist_joint]``; the last link is the hand.

    The leading axes ``...`` (frames) are the same for every input; an input without them
    (one pose, one twist, one joint state) holds for every frame.

    Parameters
    ----------
    base_pose : array_like, shape (..., 4, 4)
    base_twist : array_like, shape (..., 6)
    joints : sequence of Joint
        The joints from the base outwards; joint ``i`` carries link ``i`` on link ``i-1``.
    q, q_dot : sequence of array_like, each shape (..., dof_i)
        Coordinates and rates of each joint, one entry per joint.

    Returns
    -------
    ChainState
        Every pose and twist has the same leading (frame) shape.

    Raises
    ------
    WristlibError
        If the leading shapes of ``base_pose``, ``base_twist``, the ``q`` and the ``q_dot``
        differ. Each must have the chain's frame shape or none (a single pose, twist or
        joint state, used for every frame).

    Examples
    --------
    A forearm at rest at the origin and a hinge at a quarter turn: the hand's pose is
    ``T_1 = T_0 G_1`` (eq. 8).

    >>> import numpy as np
    >>> from wristlib.joints import HingeJoint
    >>> state = chain_kinematics(np.eye(4), np.zeros(6), [HingeJoint()], [[np.pi / 2]],
    ...                          [[1.0]])
    >>> state.poses[1][:3, 0].round(12) + 0.0, state.twists[1] + 0.0
    (array([0., 1., 0.]), array([0., 0., 1., 0., 0., 0.]))
    """
    joints, q, q_dot = _entries(joints, "joints"), _entries(q, "q"), _entries(q_dot, "q_dot")
    _checks.require(len(joints) == len(q) == len(q_dot), f"joints, q and q_dot must have one "
                    f"entry per joint; got {len(joints)}, {len(q)} and {len(q_dot)}. For one "
                    f"joint pass lists of one: [joint], [q], [q_dot].")
    T = lie._checked_pose(base_pose, name="base_pose")
    v = _checks.shaped(base_twist, (6,), "base_twist", "the base link's body twist (ω, v)")
    frames = {"base_pose": T.shape[:-2], "base_twist": v.shape[:-1]}
    links = []
    for i, (joint, qi, qdi) in enumerate(zip(joints, q, q_dot, strict=True)):
        dof = _checks.joint(joint, f"joints[{i}]", _JOINT)
        try:
            G, S = joint.G(qi), np.asarray(joint.S(qi), dtype=float)
        except ValueError as err:
            raise WristlibError(f"q[{i}] does not suit joints[{i}] ({type(joint).__name__}): "
                                f"{err}") from None
        qd = _checks.shaped(qdi, (dof,), f"q_dot[{i}]",
                            f"rates of joints[{i}]'s {dof} variable(s)")
        frames[f"q[{i}]"], frames[f"q_dot[{i}]"] = G.shape[:-2], qd.shape[:-1]
        links.append((G, S, qd))
    # NumPy would broadcast a q_dot of 1 frame against a q of 5, or 3 base poses against 2
    # twists, into a state whose links have different numbers of frames. Only "one for all
    # frames" (no leading axes) is a meaningful broadcast here.
    shapes = {shape for shape in frames.values() if shape != ()}
    listed = ", ".join(f"{name} {shape}" for name, shape in frames.items())
    _checks.require(len(shapes) <= 1, f"the leading (frame) shapes of the chain's inputs must "
                    f"agree; got {listed}. Give each one entry per frame (or a single one, with "
                    f"no leading axes, for every frame).")
    lead = shapes.pop() if shapes else ()
    poses, twists = [T], [v]
    for G, S, qd in links:
        poses.append(poses[-1] @ G)  # eq. (8)
        # eq. (26), u = S q̇ of eq. (28)
        twists.append(_transport(G, twists[-1]) + (S @ qd[..., None])[..., 0])
    return ChainState(poses=tuple(_frames(T, lead + (4, 4)) for T in poses),
                      twists=tuple(_frames(v, lead + (6,)) for v in twists))


def _frames(x: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """``x`` given for every frame at once repeated to ``shape`` (a writable copy)."""
    return x if x.shape == shape else np.broadcast_to(x, shape).copy()
