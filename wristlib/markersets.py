"""Named marker sets: which markers of a real capture play ``q1``, ``q2``, ``q3`` and ``p``.

The paper's eq. (1) needs three forearm markers and one on the back of the hand. Captures made
with a laboratory's standard marker set name them; this module knows two sets and says which
marker plays which role:

``plugingait`` (Vicon Plug-in Gait, upper limb), side ``R`` or ``L``
    ``q1`` = ``FRM`` (or ``FRA``), the forearm marker; ``q2`` = ``WRA``, the wrist bar's radial
    (thumb-side) end at the radial styloid; ``q3`` = ``WRB``, its ulnar end; ``p`` = ``FIN``,
    on the back of the hand at the second metacarpal. Names may carry a subject prefix
    (``Derrick:RWRA``), found as a unique suffix by :meth:`Capture.resolve`.
``isb`` (ISB-style names, as Qualisys writes them), side ``R`` or ``L``
    ``q2`` = ``R_RSP`` (radial styloid), ``q3`` = ``R_UHE`` (ulnar head), ``p`` = ``R_HM2``
    (second metacarpal head); ``q1`` is the first of ``WAND4``, ``WAND3``, ``HLE``, ``HME``
    that keeps its distances to RSP and UHE within :data:`RIGID_SPREAD_M`; if none does, the
    set does not apply and the message says so. In the Qualisys walk, ``R_WAND4`` and
    ``L_WAND4`` keep them within 5 and 6 mm and ``WAND3`` (on the upper arm) does not (31 and
    30 mm); the humeral epicondyles keep them too, within 10 mm, because the elbow hardly
    moves in a walk, so this test cannot tell a forearm marker from an arm marker there.

**The frame's signs.** With ``q1`` proximal and ``q2``, ``q3`` at the radial and ulnar sides of
the wrist, eq. (1) gives on a right arm: ``x'`` from ``q1`` towards the radial styloid (distal),
``y'`` = the normal ``(q2 - q1) x (q3 - q1)``, which points to the **palm**, and ``z' = x' x y'``
towards the **radial** side. On a left arm the same three markers run the other way round the
triangle, so ``y'`` points to the back of the hand while ``x'`` and ``z'`` keep their meaning.
For the left side, wristlib therefore **mirrors** the hand's coordinates, ``y' -> -y'`` (the
reflection that maps a left arm onto a right one): after it, ``+y'`` is palmar and ``+z'``
radial on both sides, and a left wrist's fit can be compared with a right one's. (The checks on
the real captures in the tests confirm these signs: the hand marker on the back of the hand has
``y' < 0`` on right arms and ``y' > 0`` on left arms before the mirror.)

**Rigid forearm markers.** Eq. (1) assumes the three forearm markers are fixed to one another.
:func:`forearm_rigidity` measures how much each pair's distance varies (the 5th to 95th
percentile range, so that a few mislabelled frames do not count), and :func:`resolve` and
:func:`hand_points` warn with a :class:`WristlibWarning` naming the marker and its
spread when it exceeds :data:`RIGID_SPREAD_M`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import combinations

import numpy as np

from ._checks import require
from .capture import Capture, hand_in_forearm, to_forearm
from .errors import MarkerNotFoundError, WristlibWarning
from .formats import warn

__all__ = ["MARKER_SETS", "RIGID_SPREAD_M", "WristMarkers", "explicit", "forearm_rigidity",
           "hand_points", "matching_sets", "resolve", "wrist_angles"]

# Two skin markers that each slide up to 5 mm over the bone (the rough soft-tissue case of
# wristlib.synth) change their distance by up to 10 mm; more than that, and one of them is not
# on the same rigid body (as when it sits on the humerus or the forearm twists under it).
RIGID_SPREAD_M = 0.010

SIDES = ("R", "L")


@dataclass(frozen=True)
class _Set:
    description: str
    q1: tuple[str, ...]  # candidates, in order of preference
    q2: str
    q3: str
    hand: str
    separator: str  # between the side letter and the name: "" (RWRA) or "_" (R_RSP)
    choose_q1_by_rigidity: bool = False

    def name(self, side: str, marker: str) -> str:
        """The marker's name on ``side``: ``RWRA``, ``R_RSP``."""
        return f"{side}{self.separator}{marker}"


MARKER_SETS = {
    "plugingait": _Set("Vicon Plug-in Gait upper limb", ("FRM", "FRA"), "WRA", "WRB", "FIN", ""),
    "isb": _Set("ISB-style names (Qualisys)", ("WAND4", "WAND3", "HLE", "HME"), "RSP", "UHE",
                "HM2", "_", choose_q1_by_rigidity=True),
}


@dataclass(frozen=True)
class WristMarkers:
    """The markers of a capture that play eq. (1)'s roles, and how the result is mirrored.

    Attributes
    ----------
    forearm : (str, str, str)
        Full marker names playing ``q1``, ``q2``, ``q3``.
    hand : str
        Full name of the marker playing ``p``.
    side : str
        ``"R"``, ``"L"``, or ``""`` when not known (explicit names).
    markerset : str
        The set's name, or ``"explicit"``.
    mirrored : bool
        True for a left side: ``y'`` of the hand is negated (see the module docstring).
    spreads : dict
        ``(name, name) -> metres``: the 5-95 % range of each forearm pair's distance.
    """

    forearm: tuple[str, str, str]
    hand: str
    side: str = ""
    markerset: str = "explicit"
    mirrored: bool = False
    spreads: dict = field(default_factory=dict, compare=False)

    def describe(self) -> str:
        """One line naming the markers and their roles, for the command line."""
        roles = ", ".join(f"{name} (q{i})" for i, name in enumerate(self.forearm, start=1))
        text = f"forearm {roles}; hand {self.hand} (p)"
        if self.markerset != "explicit":
            text = f"{self.markerset} --side {self.side}: " + text
        if self.mirrored:
            text += "; left side mirrored (y' -> -y', so +y' is palmar as on a right arm)"
        return text


def _find(capture: Capture, name: str) -> str | None:
    try:
        return capture.resolve(name)
    except MarkerNotFoundError:
        return None


def _spread(capture: Capture, a: str, b: str) -> float:
    distance = np.linalg.norm(capture.marker(a) - capture.marker(b), axis=1)
    distance = distance[np.isfinite(distance)]
    if distance.size < 2:
        return float("nan")
    return float(np.ptp(np.percentile(distance, [5, 95])))


def forearm_rigidity(capture: Capture, forearm: Sequence[str]) -> dict:
    """How much each pair of forearm markers changes its distance: ``(a, b) -> metres``.

    The spread is the 5th to 95th percentile range of the distance over the frames where both
    markers are present.
    """
    full = [capture.resolve(name) for name in forearm]
    return {(a, b): _spread(capture, a, b) for a, b in combinations(full, 2)}


def _measured(capture: Capture, forearm: tuple[str, str, str], hand: str, side: str,
              markerset: str = "explicit") -> WristMarkers:
    """The markers, with their forearm's spreads, mirrored on the left side.

    Warns, naming the least rigid forearm marker and its spreads, when one is not rigid.
    """
    spreads = forearm_rigidity(capture, forearm)
    markers = WristMarkers(forearm, hand, side, markerset, side == "L", spreads)
    if spreads and max(spreads.values()) > RIGID_SPREAD_M:
        names = sorted({name for pair in spreads for name in pair})
        # The marker whose two distances vary most is the one off the rigid body.
        worst = max(names, key=lambda n: sum(v for pair, v in spreads.items() if n in pair))
        shown = ", ".join(f"to {other} by {1000 * value:.1f} mm" for pair, value
                          in spreads.items() if worst in pair for other in pair if other != worst)
        warn(f"the forearm markers are not fixed to one another: {worst} changes its distance "
             f"{shown} (5-95 % range), more than the {1000 * RIGID_SPREAD_M:.0f} mm soft tissue "
             f"explains; eq. (1)'s frame then moves with {worst}, not with the forearm alone: "
             "check where it sits (on the humerus? on a twisting part of the forearm?)",
             WristlibWarning)
    return markers


def _roles(capture: Capture, kind: _Set, side: str) -> tuple[tuple[str, str, str], str]:
    """The full names playing q1, q2, q3 and p; a MarkerNotFoundError naming a missing one.

    ``q1`` is the first of the set's candidates present in the capture (for ``isb``, the first
    that keeps its distances to q2 and q3 rigid: a marker on the humerus (HLE, HME) keeps its
    distances too while the elbow is still, so the forearm wand comes first).
    """
    found = {}
    for role in ("q2", "q3", "hand"):
        found[role] = _find(capture, kind.name(side, getattr(kind, role)))
        require(found[role], f"no marker {kind.name(side, getattr(kind, role))!r} ({role}) in "
                "this capture", MarkerNotFoundError)
    q2, q3 = found["q2"], found["q3"]
    present = [hit for name in kind.q1 if (hit := _find(capture, kind.name(side, name)))]
    require(present, f"no forearm marker {' or '.join(kind.name(side, n) for n in kind.q1)} "
            "(q1) in this capture", MarkerNotFoundError)
    if kind.choose_q1_by_rigidity:
        spreads = {name: max(_spread(capture, name, q2), _spread(capture, name, q3))
                   for name in present}
        listed = ", ".join(f"{name} {1000 * value:.1f} mm" for name, value in spreads.items())
        present = [name for name in present if spreads[name] <= RIGID_SPREAD_M]
        require(present, f"no third marker keeps its distances to {q2} and {q3} within "
                f"{1000 * RIGID_SPREAD_M:.0f} mm (largest 5-95 % range of the two: {listed}), "
                "so none is fixed to the forearm and eq. (1) has no frame here; name three "
                "forearm markers explicitly", MarkerNotFoundError)
    return (present[0], q2, q3), found["hand"]


def resolve(capture: Capture, markerset: str, side: str) -> WristMarkers:
    """The markers of a named set in ``capture``, for one side; warns if not rigid.

    Raises
    ------
    MarkerNotFoundError
        A marker of the set missing from the capture (the message names it, and the sets the
        capture does match).
    WristlibError
        An unknown set or side.
    """
    require(markerset in MARKER_SETS, f"unknown marker set {markerset!r}; known: "
            f"{', '.join(MARKER_SETS)}")
    require(side in SIDES, f"side must be 'R' or 'L', got {side!r}")
    try:
        forearm, hand = _roles(capture, MARKER_SETS[markerset], side)
    except MarkerNotFoundError as err:
        matches = "; ".join(matching_sets(capture)) or "no known set"
        raise MarkerNotFoundError(f"marker set {markerset} --side {side}: {err}; this capture "
                                  f"matches: {matches}") from None
    return _measured(capture, forearm, hand, side, markerset)


def explicit(capture: Capture, forearm: Sequence[str], hand: str, side: str = "") -> WristMarkers:
    """Markers named by the user, resolved to full names; ``side="L"`` mirrors. Warns as above."""
    require(side in ("", *SIDES), f"side must be 'R', 'L' or '' (not mirrored), got {side!r}")
    full = tuple(capture.resolve(name) for name in forearm)
    require(len(full) == 3, f"forearm must name three markers (q1, q2, q3), got {forearm!r}")
    return _measured(capture, full, capture.resolve(hand), side)


def matching_sets(capture: Capture) -> list[str]:
    """Every named set and side whose markers the capture has, described (for ``info``)."""
    found = []
    for markerset, kind in MARKER_SETS.items():
        for side in SIDES:
            try:
                found.append(WristMarkers(*_roles(capture, kind, side), side, markerset,
                                          mirrored=side == "L").describe())
            except MarkerNotFoundError:
                continue
    return found


def hand_points(capture: Capture, markers: WristMarkers):
    """The hand marker in the forearm frame of eq. (1), mirrored for a left side.

    Returns
    -------
    points : (n, 3) array
        ``p'`` in metres (``y'`` negated when ``markers.mirrored``), NaN where not valid.
    valid : (n,) bool array
    """
    points, valid = hand_in_forearm(capture, markers.forearm, markers.hand)
    if markers.mirrored:
        points = points * np.array([1.0, -1.0, 1.0])
    return points, valid


def wrist_angles(capture: Capture, markers: WristMarkers):
    """Flexion and deviation of the hand marker about the wrist, radians, per frame.

    The wrist centre is the midpoint of ``q2`` and ``q3`` (the radial and ulnar wrist markers
    in both named sets), the radial axis runs from ``q3`` to ``q2``, the long axis from ``q1``
    to the centre (made perpendicular to the radial axis), and the palmar axis is ``y'``
    (mirrored on a left side). Flexion is the angle of the hand marker towards the palm
    (positive palmar), deviation towards the radius (positive radial), both in the plane of the
    long axis. Only the spans mean much: the hand marker sits on the back of the hand, so its
    neutral angles are not zero.
    """
    q1, q2, q3 = (capture.marker(name) for name in markers.forearm)
    # The hand and the two wrist markers in one frame of eq. (1), computed once.
    p, q2, q3 = to_forearm(np.stack([capture.marker(markers.hand), q2, q3]), q1, q2, q3) * (
        np.array([1.0, -1.0, 1.0]) if markers.mirrored else 1.0)
    valid = np.isfinite(p).all(axis=1)
    centre = (q2 + q3) / 2
    radial = (q2 - q3) / np.linalg.norm(q2 - q3, axis=1, keepdims=True)
    long = centre - radial * np.sum(centre * radial, axis=1, keepdims=True)
    long /= np.linalg.norm(long, axis=1, keepdims=True)
    v = p - centre
    along = np.sum(v * long, axis=1)
    flexion = np.where(valid, np.arctan2(v[:, 1], along), np.nan)
    deviation = np.where(valid, np.arctan2(np.sum(v * radial, axis=1), along), np.nan)
    return flexion, deviation
