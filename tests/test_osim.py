"""wristlib.osim: the OpenSim model of a fitted wrist, checked with OpenSim 4 itself.

The comparison of the two inverse kinematics (OpenSim's InverseKinematicsTool on the written
model and TRC; eq. (1) + ``ik.track``) rests on two facts:

1. Given a forearm pose, both place the hand at a closest point of the same ellipsoid (the
   wrist's two coordinates reach every point of it, and the forearm markers do not depend on
   them), so a hand error is the distance ``d(x)`` of the hand target ``x``, expressed in that
   forearm pose, to the ellipsoid. ``d`` is 1-Lipschitz: ``|d(x) − d(y)| ≤ |x − y|``. So per
   frame ``|e_OpenSim − e_wristlib| ≤ |x_OpenSim − x_eq1|``, exactly, where ``x_OpenSim`` is
   the target in OpenSim's forearm pose (from the motion it writes, to its 8 printed
   decimals: ~1e-8 m, hence the slack ``_PRINTED``).
2. With weights falling by ``ρ = IK_LEVEL_RATIO`` from q1 to q2 to q3 to the hand
   (``osim.ik_weights``), the weighted least-squares forearm pose tends to the eq. (1)
   frame. The eq. (1) frame leaves q1 no residual, q2 one along x' only (r₂) and q3 one in
   the x'z' plane only (r₃); the hand's is along the ellipsoid's normal (r_p). To first order
   each of these pulls the pose against the weight of the marker before it: r₂ moves the
   origin by ``ρ r₂``; r₃ (lever |q₃| about q1) turns x' by ``ρ r₃ |q₃| / L₂²`` against q2
   at L₂; r_p (lever h_p, the hand's distance from the x' axis) turns the frame about x' by
   ``ρ r_p h_p / L₃²`` against q3 at L₃ from that axis. The hand target, at L_p from q1 and
   h_p from x', then moves by at most ``ρ (r₂ + r₃ |q₃| L_p / L₂² + r_p h_p² / L₃²)``. On the
   book's capture L₂ = 100 mm, q₃ = (50, 0, -40) mm (|q₃| = 64 mm, L₃ = 40 mm), L_p ≤ 245 mm,
   h_p ≤ 77 mm, and the residuals stay below 1.3 mm (q2, q3 about their mean places; the
   hand within 1 mm of its ellipsoid): ``1e-2 · 1.3 mm · (1 + 1.6 + 3.7) ≈ 0.08 mm``, so
   ``_TOLERANCE_M`` is 0.1 mm on the target's movement and on ``|e_OpenSim − e_wristlib|``;
   what is measured is printed (and recorded in the book's inverse-kinematics chapter).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wristlib import fit_command, ik
from wristlib import osim as wo
from wristlib.capture import read_capture
from wristlib.cli import main
from wristlib.errors import FileFormatError, MarkerNotFoundError, WristlibError
from wristlib.fit_command import _MIRROR, _unmirrored
from wristlib.joints import SimbodyEllipsoidJoint

_PRINTED = 1e-7
_TOLERANCE_M = 1e-4
# 120 frames (2 s) of flexion: OpenSim's IK at accuracy 1e-12 takes about 0.1 s a frame.
_FRAMES = slice(1200, 1320)


# The same capture with the same options is fitted once (tests/conftest.py): through the command
# and through fit_command.fit_capture, as the tests below do both.
pytestmark = pytest.mark.usefixtures("fit_each_capture_once")


@pytest.fixture(scope="module")
def fitted(repo, fit_each_capture_once):
    result = fit_command.fit_capture(repo / "data" / "wrist_capture.csv")
    model = wo.wrist_model(result["refined"], result["capture"], result["points"])
    return result, model


@pytest.fixture(scope="module")
def files(fitted, tmp_path_factory):
    result, model = fitted
    folder = tmp_path_factory.mktemp("osim")
    return (wo.write_osim(folder / "wrist.osim", model),
            wo.write_trc(folder / "wrist.trc", result["capture"]), folder)


# ---------------------------------------------------------------------------------------------
# without OpenSim


@given(st.lists(st.floats(-3.1, 3.1), min_size=3, max_size=3).filter(
    lambda a: abs(a[1]) < 1.5))
def test_xyz_angles_invert_xyz_rotation(angles):
    assert np.allclose(wo.xyz_angles(wo.xyz_rotation(angles)), angles, atol=1e-9)


def test_joint_frame_puts_the_hand_on_z_and_the_pole_where_it_does_not_go(fitted):
    result, model = fitted
    R = model.joint_frame[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.linalg.det(R) > 0
    assert sorted(model.radii) == sorted(result["refined"].radii)
    pts = result["points"][result["valid"]]
    local = (pts - model.joint_frame[:3, 3]) @ R / model.radii
    local /= np.linalg.norm(local, axis=1, keepdims=True)
    mean = local.mean(axis=0)
    assert mean[2] > 2 * np.abs(mean[:2]).max(), "on average the hand points along +z"
    # the poles of Rx Ry (cos q2 = 0) are the ±x axis: the hand stays far from them
    assert np.max(np.abs(local[:, 0])) < np.max(np.abs(local[:, 1]))
    assert np.max(np.abs(local[:, 0])) < np.sin(np.radians(60))


def test_locked_spin_joint_is_simbodys_with_q3_zero(fitted):
    _, model = fitted
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (20, 2))
    full = SimbodyEllipsoidJoint(model.radii, G0=model.joint_frame)
    q3 = np.column_stack([q, np.zeros(20)])
    joint = model.joint()
    assert joint.dof == 2
    assert np.allclose(joint.G(q), full.G(q3), atol=1e-15)
    assert np.allclose(joint.S(q), full.S(q3)[..., :2], atol=1e-15)
    # q3 moves the hand's frame but not its origin: why it is the coordinate locked
    spun = q3 + [0, 0, 0.7]
    assert np.allclose(full.position(spun), joint.position(q), atol=1e-15)
    assert not np.allclose(full.G(spun), joint.G(q))


def test_forearm_markers_sit_where_eq1_puts_them(fitted):
    _, model = fitted
    q1, q2, q3 = (model.markers[name] for name in ("q1", "q2", "q3"))
    assert np.allclose(q1, 0, atol=1e-15)
    assert np.allclose(q2[1:], 0, atol=1e-15) and q2[0] > 0
    assert abs(q3[1]) < 1e-15


def test_document_has_the_papers_joint_and_the_captures_markers(fitted):
    import xml.etree.ElementTree as ET

    _, model = fitted
    root = ET.fromstring(wo.osim_xml(model))
    joint = root.find(".//EllipsoidJoint")
    radii = [float(v) for v in joint.find("radii_x_y_z").text.split()]
    assert radii == list(model.radii)
    locked = {c.get("name"): c.find("locked").text for c in joint.iter("Coordinate")}
    assert locked == {"wrist_rx": "false", "wrist_ry": "false", "wrist_rz": "true"}
    markers = {m.get("name"): m.find("socket_parent_frame").text for m in root.iter("Marker")}
    assert markers == {"q1": "/bodyset/forearm", "q2": "/bodyset/forearm",
                       "q3": "/bodyset/forearm", "p": "/bodyset/hand"}


def test_bad_input_gets_a_clear_error(fitted, tmp_path):
    result, model = fitted
    with pytest.raises(WristlibError, match="Ellipsoid"):
        wo.wrist_model(result["sphere"], result["capture"], result["points"])
    with pytest.raises(MarkerNotFoundError, match="cannot place the markers.*nose"):
        wo.wrist_model(result["refined"], result["capture"], result["points"], hand="nose")
    with pytest.raises(WristlibError, match=r"\.osim"):
        wo.write_osim(tmp_path / "wrist.xml", model)
    with pytest.raises(WristlibError, match="does not exist"):
        wo.write_trc(tmp_path / "no" / "wrist.trc", result["capture"])
    spaced = result["capture"].select(["q1", "q2", "q3", "p"], rename={"p": "hand marker"})
    with pytest.raises(WristlibError, match="spaces"):
        wo.write_trc(tmp_path / "wrist.trc", spaced)
    (tmp_path / "bad.mot").write_text("no header\n")
    with pytest.raises(FileFormatError, match="endheader"):
        wo.read_motion(tmp_path / "bad.mot")


# ---------------------------------------------------------------------------------------------
# with OpenSim


def _load(osim, path):
    model = osim.Model(str(path))
    return model, model.initSystem()


def test_opensim_loads_the_model_and_reads_the_trc(peer, files, fitted):
    osim = peer("opensim")
    model_path, trc_path, _ = files
    model, _ = _load(osim, model_path)
    names = [model.getCoordinateSet().get(i).getName() for i in range(9)]
    assert names == list(wo.FOREARM_COORDINATES + wo.WRIST_COORDINATES)
    assert model.getCoordinateSet().get("wrist_rz").getDefaultLocked()
    assert [model.getMarkerSet().get(i).getName() for i in range(4)] == ["q1", "q2", "q3", "p"]
    table = osim.TimeSeriesTableVec3(str(trc_path))
    capture = fitted[0]["capture"]
    assert table.getNumRows() == capture.n_frames
    assert table.getTableMetaDataAsString("Units") == "mm"
    row = table.getRowAtIndex(17)
    p = row[3]
    assert np.allclose([p.get(i) for i in range(3)], capture.marker("p")[17] * 1000, atol=1e-4)


def test_hand_marker_in_ground_matches_wristlib_to_1e_9(peer, files, fitted):
    osim = peer("opensim")
    _, model = fitted
    osim_model, state = _load(osim, files[0])
    coordinates = osim_model.getCoordinateSet()
    marker = osim_model.getMarkerSet().get("p")
    rng = np.random.default_rng(15)
    for _ in range(25):
        forearm_q = np.concatenate([rng.uniform(-np.pi, np.pi, 3), rng.uniform(-1, 1, 3)])
        wrist_q = rng.uniform(-np.pi, np.pi, 2)
        for name, value in zip(wo.FOREARM_COORDINATES + wo.WRIST_COORDINATES[:2],
                               np.concatenate([forearm_q, wrist_q]), strict=True):
            coordinates.get(name).setValue(state, float(value), False)
        osim_model.realizePosition(state)
        v = marker.getLocationInGround(state)
        theirs = np.array([v.get(i) for i in range(3)])
        assert np.allclose(theirs, model.hand_in_ground(forearm_q, wrist_q), atol=1e-9, rtol=0)


def test_opensim_ik_matches_wristlib_tracking(peer, files, fitted, monkeypatch):
    peer("opensim")
    result, model = fitted
    model_path, trc_path, folder = files
    monkeypatch.chdir(folder)
    capture = result["capture"]
    time, forearm_q, wrist_q = wo.opensim_ik(model_path, trc_path, model,
                                             capture.time[_FRAMES.start],
                                             capture.time[_FRAMES.stop - 1], folder)
    frames = np.rint(time * capture.rate_hz).astype(int)
    assert list(frames) == list(range(_FRAMES.start, _FRAMES.stop))
    p = capture.marker("p")[frames]
    e_opensim = np.linalg.norm(model.hand_in_ground(forearm_q, wrist_q) - p, axis=1)
    targets = result["points"][frames]
    tracked = ik.track(model.joint(), targets)
    assert tracked.converged.all()
    G = wo.forearm_pose(forearm_q)
    x_opensim = np.einsum("nji,nj->ni", G[:, :3, :3], p - G[:, :3, 3])
    moved = np.linalg.norm(x_opensim - targets, axis=1)
    difference = np.abs(e_opensim - tracked.error)
    print(f"hand error, mean: OpenSim {e_opensim.mean() * 1e3:.4f} mm, wristlib "
          f"{tracked.error.mean() * 1e3:.4f} mm; |difference| max {difference.max() * 1e6:.2f}"
          f" µm, median {np.median(difference) * 1e6:.2f} µm; forearm target moved max "
          f"{moved.max() * 1e6:.2f} µm")
    assert np.all(difference <= moved + _PRINTED), "OpenSim's hand is not at a closest point"
    assert moved.max() < _TOLERANCE_M
    assert difference.max() < _TOLERANCE_M


def test_cli_writes_a_model_opensim_loads(peer, repo, tmp_path, monkeypatch, capsys):
    osim = peer("opensim")
    monkeypatch.chdir(tmp_path)
    status = main(["fit", str(repo / "data" / "wrist_capture.csv"), "--osim", "wrist.osim",
                   "--trc", "wrist.trc", "--no-figure"])
    assert status == 0
    out = capsys.readouterr().out
    assert "wrote the OpenSim model to wrist.osim" in out and "placeholders" in out
    model, _ = _load(osim, tmp_path / "wrist.osim")
    assert model.getNumBodies() == 2
    assert osim.TimeSeriesTableVec3("wrist.trc").getNumRows() == 3600


def test_real_capture_with_dropouts(peer, real_captures, tmp_path, monkeypatch):
    osim = peer("opensim")
    monkeypatch.chdir(tmp_path)
    path = real_captures / "kinematics_racing_full.c3d"
    forearm, hand = ("ForearmR1", "ForearmR2", "ForearmR3"), "GloveR1"
    result = fit_command.fit_capture(path, forearm=forearm, hand=hand)
    best = result["refined"] or result["algebraic"]
    model = wo.wrist_model(best, result["capture"], result["points"], forearm=forearm, hand=hand)
    wo.write_osim("real.osim", model)
    capture = read_capture(path).select([*forearm, hand])
    wo.write_trc("real.trc", capture)
    osim_model, _ = _load(osim, tmp_path / "real.osim")
    assert osim_model.getMarkerSet().contains(hand)
    table = osim.TimeSeriesTableVec3("real.trc")
    assert table.getNumRows() == capture.n_frames
    column = list(table.getColumnLabels()).index(hand)
    missing = capture.missing(hand)
    assert missing.any(), "the real capture was chosen for its drop-outs"
    first, present = int(np.argmax(missing)), int(np.argmin(missing))
    assert np.isnan(table.getRowAtIndex(first)[column].get(0)), "a drop-out reaches OpenSim"
    assert np.isfinite(table.getRowAtIndex(present)[column].get(0))
    # and wristlib reads the same file back with the same drop-outs
    again = read_capture("real.trc")
    for name in capture.names:
        assert np.array_equal(again.missing(name), capture.missing(name))


def test_a_left_arm_model_is_its_unmirrored_fit(real_captures, tmp_path, capsys):
    # --side L fits the left arm in its mirror image (y' -> -y'); the model must be the left
    # arm in its own forearm frame of eq. (1): the same surface as the unmirrored fit's.
    capture = real_captures / "biomechzoo_hockey_ti003.c3d"
    left = tmp_path / "left.osim"
    status = main(["fit", str(capture), "--no-figure", "--markerset", "plugingait",
                   "--side", "L", "--osim", str(left)])
    assert status == 0
    assert "unmirrored" in capsys.readouterr().out
    mirrored = fit_command.fit_capture(capture, markerset="plugingait", side="L")
    markers = mirrored["markers"]
    plain = fit_command.fit_capture(capture, forearm=markers.forearm, hand=markers.hand)
    assert mirrored["refined"] is None and plain["refined"] is None  # both runaway: algebraic
    ours = wo.wrist_model(_unmirrored(mirrored["algebraic"]), mirrored["capture"],
                          mirrored["points"] * _MIRROR, markers.forearm, markers.hand)
    theirs = wo.wrist_model(plain["algebraic"], plain["capture"], plain["points"],
                            markers.forearm, markers.hand)

    def shape(model):
        axes = model.joint_frame[:3, :3]
        return (axes / model.radii**2) @ axes.T

    assert np.allclose(ours.joint_frame[:3, 3], theirs.joint_frame[:3, 3], atol=1e-12)
    assert np.allclose(ours.radii, theirs.radii, atol=1e-12, rtol=0)
    assert np.allclose(shape(ours), shape(theirs), rtol=1e-9, atol=0)
    assert np.allclose(ours.joint_frame[:3, 2], theirs.joint_frame[:3, 2], atol=1e-12)
    # the mirrored fit written unchanged would put the centre on the other side of x'z'
    assert abs(ours.joint_frame[1, 3]) > 1e-3
    written = left.read_text(encoding="utf-8")
    assert wo.osim_xml(ours).split("<radii_x_y_z>")[1][:60] in written


def test_the_trc_beside_a_real_model_holds_the_models_markers(real_captures, tmp_path):
    # The hockey shot has a marker "Stick 1", a name OpenSim refuses; the TRC carries only the
    # four markers of the model, so both files are written.
    status = main(["fit", str(real_captures / "biomechzoo_hockey_ti003.c3d"), "--no-figure",
                   "--markerset", "plugingait", "--side", "R",
                   "--osim", str(tmp_path / "hockey.osim"), "--trc", str(tmp_path / "hockey.trc")])
    assert status == 0
    assert (tmp_path / "hockey.osim").is_file()
    assert list(read_capture(tmp_path / "hockey.trc").names) == ["RFRM", "RWRA", "RWRB", "RFIN"]
