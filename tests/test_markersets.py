"""Named marker sets (wristlib.markersets): roles, prefixes, the left side's mirror, rigidity."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from wristlib.capture import Capture, hand_in_forearm, read_capture
from wristlib.errors import MarkerNotFoundError, WristlibError, WristlibWarning
from wristlib.markersets import (
    explicit,
    hand_points,
    matching_sets,
    resolve,
    wrist_angles,
)
from wristlib.synth import simulate_capture

PIG = {"q1": "FRM", "q2": "WRA", "q3": "WRB", "p": "FIN"}


@pytest.fixture(scope="module")
def simulated():
    capture, _ = simulate_capture(duration_s=10.0, seed=3)
    return capture


def _renamed(capture, side="R", prefix="", mirror=False):
    """The simulated capture under Plug-in Gait names; ``mirror`` reflects it (x -> -x)."""
    flip = np.array([-1.0, 1.0, 1.0]) if mirror else np.ones(3)
    markers = {f"{prefix}{side}{PIG[n]}": capture.marker(n) * flip for n in PIG}
    return Capture(capture.time, markers, capture.rate_hz)


@pytest.mark.parametrize("prefix", ["", "Derrick:"])
def test_plugingait_gives_the_roles_with_or_without_a_subject_prefix(simulated, prefix):
    capture = _renamed(simulated, prefix=prefix)
    with warnings.catch_warnings():
        warnings.simplefilter("error", WristlibWarning)  # a rigid simulated forearm
        markers = resolve(capture, "plugingait", "R")
    assert markers.forearm == (f"{prefix}RFRM", f"{prefix}RWRA", f"{prefix}RWRB")
    assert markers.hand == f"{prefix}RFIN" and not markers.mirrored
    points, valid = hand_points(capture, markers)
    expected, _ = hand_in_forearm(simulated)
    np.testing.assert_array_equal(points, expected)
    assert "RFRM (q1)" in markers.describe() and "RFIN (p)" in markers.describe()


def test_the_left_side_is_mirrored_so_that_a_mirror_image_gives_the_same_coordinates(simulated):
    # A right arm reflected through a plane is a left arm; after wristlib's mirror its hand
    # path in the forearm frame is the right arm's, point for point.
    right = resolve(_renamed(simulated), "plugingait", "R")
    left_capture = _renamed(simulated, side="L", mirror=True)
    left = resolve(left_capture, "plugingait", "L")
    assert left.mirrored and "mirrored" in left.describe()
    np.testing.assert_allclose(hand_points(left_capture, left)[0],
                               hand_points(_renamed(simulated), right)[0], atol=1e-12)
    unmirrored, _ = hand_in_forearm(left_capture, left.forearm, left.hand)
    np.testing.assert_allclose(unmirrored[:, 1], -hand_points(left_capture, left)[0][:, 1])


def test_a_forearm_marker_that_moves_against_the_others_is_named_with_its_spread(simulated):
    capture = _renamed(simulated)
    markers = dict(capture.markers)
    sway = 0.02 * np.sin(2 * np.pi * 0.5 * capture.time)[:, None] * np.array([1.0, 0, 0])
    markers["RFRM"] = markers["RFRM"] + sway  # as if it sat on the humerus
    moved = Capture(capture.time, markers, capture.rate_hz)
    with pytest.warns(WristlibWarning, match=r"RFRM changes its distance to RWRA by "
                                                    r"\d+\.\d mm, to RWRB by \d+\.\d mm"):
        resolve(moved, "plugingait", "R")
    with pytest.warns(WristlibWarning, match="RFRM changes its distance"):
        explicit(moved, ("RFRM", "RWRA", "RWRB"), "RFIN")


def _isb(simulated, wand4_moves=False):
    names = {"q2": "R_RSP", "q3": "R_UHE", "q1": "R_WAND4", "p": "R_HM2"}
    markers = {names[n]: simulated.marker(n) for n in names}
    wave = 0.03 * np.sin(2 * np.pi * 0.3 * simulated.time)[:, None] * np.array([0, 1.0, 0])
    markers["R_WAND3"] = simulated.marker("q1") + 0.1 + wave  # moving: on the upper arm
    if wand4_moves:
        markers["R_WAND4"] = markers["R_WAND4"] + wave
    return Capture(simulated.time, markers, simulated.rate_hz)


def test_isb_takes_the_third_marker_that_is_rigid_with_rsp_and_uhe(simulated):
    markers = resolve(_isb(simulated), "isb", "R")
    assert markers.forearm == ("R_WAND4", "R_RSP", "R_UHE") and markers.hand == "R_HM2"
    with pytest.raises(MarkerNotFoundError, match=r"no third marker keeps its distances to R_RSP "
                                             r"and R_UHE within 10 mm .*R_WAND4 \d+\.\d mm, "
                                             r"R_WAND3 \d+\.\d mm"):
        resolve(_isb(simulated, wand4_moves=True), "isb", "R")


def test_a_set_the_capture_does_not_have_names_the_missing_marker_and_what_it_matches(simulated):
    capture = _renamed(simulated)
    with pytest.raises(MarkerNotFoundError, match=r"no marker 'R_RSP' \(q2\).*matches: plugingait "
                                             r"--side R: forearm RFRM"):
        resolve(capture, "isb", "R")
    with pytest.raises(WristlibError, match="unknown marker set 'vicon'"):
        resolve(capture, "vicon", "R")
    with pytest.raises(WristlibError, match="side must be 'R' or 'L'"):
        resolve(capture, "plugingait", "right")
    assert matching_sets(capture) == [resolve(capture, "plugingait", "R").describe()]


def test_wrist_angles_of_a_hand_placed_by_hand():
    q1, q2, q3 = np.array([0.0, 0, 0]), np.array([0.2, 0, 0.03]), np.array([0.2, 0, -0.03])
    centre = (q2 + q3) / 2
    # y' = (q2 - q1) x (q3 - q1) is +Y here: 30 degrees towards it is 30 degrees of flexion.
    flexed = centre + 0.1 * np.array([np.cos(np.pi / 6), np.sin(np.pi / 6), 0])
    deviated = centre + 0.1 * np.array([np.cos(np.pi / 9), 0, np.sin(np.pi / 9)])
    markers = {"A": np.array([q1, q1]), "B": np.array([q2, q2]), "C": np.array([q3, q3]),
               "P": np.array([flexed, deviated])}
    capture = Capture([0.0, 0.1], markers, 10)
    flexion, deviation = wrist_angles(capture, explicit(capture, ("A", "B", "C"), "P"))
    np.testing.assert_allclose(np.degrees(flexion), [30, 0], atol=1e-9)
    np.testing.assert_allclose(np.degrees(deviation), [0, 20], atol=1e-9)


def _quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_capture(path)


def test_real_plugingait_signs_match_the_docstring_on_both_arms(real_captures):
    # FIN sits on the back of the hand: y' < 0 (palmar +) on both arms after the mirror.
    for name in ("biomechzoo_hockey_ti003.c3d", "kinematics_tennis_serve.c3d"):
        capture = _quiet(real_captures / name)
        for side in "RL":
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", WristlibWarning)
                markers = resolve(capture, "plugingait", side)
            raw, _ = hand_in_forearm(capture, markers.forearm, markers.hand)
            assert np.sign(np.nanmedian(raw[:, 1])) == (-1 if side == "R" else 1)
            assert np.nanmedian(hand_points(capture, markers)[0][:, 1]) < 0
            # The ulnar marker q3 is on the -z' side: +z' is radial on both arms.
            q3, _ = hand_in_forearm(capture, markers.forearm, markers.forearm[2])
            assert np.nanmedian(q3[:, 2]) < 0


def test_real_rigidity_hockey_rigid_tennis_forearm_marker_named(real_captures):
    hockey = _quiet(real_captures / "biomechzoo_hockey_ti003.c3d")
    with warnings.catch_warnings():
        warnings.simplefilter("error", WristlibWarning)
        for side in "RL":
            resolve(hockey, "plugingait", side)
    tennis = _quiet(real_captures / "kinematics_tennis_serve.c3d")
    with pytest.warns(WristlibWarning, match=r"Derrick:RFRM changes its distance to "
                                                    r"Derrick:RWRA by 14\.0 mm, to Derrick:RWRB "
                                                    r"by 15\.9 mm"):
        resolve(tennis, "plugingait", "R")


def test_real_qualisys_isb_forearm_wand_is_q1(real_captures):
    capture = _quiet(real_captures / "qualisys_walk.c3d")
    for side in "RL":
        markers = resolve(capture, "isb", side)
        assert markers.forearm == (f"{side}_WAND4", f"{side}_RSP", f"{side}_UHE")
        assert max(markers.spreads.values()) < 0.008
    assert len(matching_sets(capture)) == 2


@given(normal=arrays(float, 3, elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1),
       offset=st.floats(-2, 2))
@settings(max_examples=30)
def test_any_mirror_image_of_a_right_arm_reads_as_that_arm_after_the_mirror(simulated, normal,
                                                                            offset):
    # Property: whatever plane a right arm is reflected through, the left side's mirror gives
    # back the right arm's hand path exactly.
    n = normal / np.linalg.norm(normal)
    reflect = np.eye(3) - 2 * np.outer(n, n)
    right = _renamed(simulated)
    left = Capture(right.time, {name.replace("R", "L", 1): xyz @ reflect + offset * n
                                for name, xyz in right.markers.items()}, right.rate_hz)
    expected = hand_points(right, resolve(right, "plugingait", "R"))[0]
    got = hand_points(left, resolve(left, "plugingait", "L"))[0]
    np.testing.assert_allclose(got, expected, atol=1e-9)
