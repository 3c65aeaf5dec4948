"""Tests of ``wristlib fit``: the book's capture, a real C3D with drop-outs, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wristlib.cli import main

# The same capture with the same options is fitted once (tests/conftest.py): the text and the
# JSON of one fit are tested apart without refining its ellipsoid twice.
pytestmark = pytest.mark.usefixtures("fit_each_capture_once")


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_fit_of_the_book_capture_prints_the_fits_and_writes_figure_3(repo, in_tmp, capsys):
    status = main(["fit", str(repo / "data" / "wrist_capture.csv")])
    out = capsys.readouterr().out
    assert status == 0
    assert "ellipsoid, algebraic (li-griffiths k=4)" in out
    assert "ellipsoid, refined (orthogonal distance)" in out
    assert "frames: 3600, used 3600, skipped 0" in out
    figure = in_tmp / "wrist_capture_figure3.png"
    assert figure.is_file() and figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_json_output_reproduces_the_truth(repo, in_tmp, capsys):
    truth = json.loads((repo / "data" / "wrist_capture_truth.json").read_text())
    status = main(["fit", str(repo / "data" / "wrist_capture.csv"), "--json", "--no-figure",
                   "--mesh", str(in_tmp / "joint.stl")])
    assert status == 0
    result = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(result["refined"]["radii"], truth["radii"], atol=0.3e-3)
    assert result["figure"] is None
    assert (in_tmp / "joint.stl").stat().st_size > 1000
    assert result["sphere"]["radius"] < result["refined"]["radii"][0]
    assert result["frames_used"] == 3600


def test_real_c3d_with_dropouts_is_fitted_and_its_dropouts_reported(real_captures, in_tmp,
                                                                   capsys):
    import ezc3d

    path = real_captures / "kinematics_racing_full.c3d"
    status = main(["fit", str(path), "--forearm", "ForearmR1,ForearmR2,ForearmR3",
                   "--hand", "GloveR1", "--json", "--figure", str(in_tmp / "fig3.png")])
    captured = capsys.readouterr()
    assert status == 0
    result = json.loads(captured.out)
    # Count the frames with a missing marker straight from the file, independently of the
    # loaders.
    c3d = ezc3d.c3d(str(path))
    labels = c3d["parameters"]["POINT"]["LABELS"]["value"]
    data = c3d["data"]["points"][:3]
    used = [labels.index(n) for n in ("ForearmR1", "ForearmR2", "ForearmR3", "GloveR1")]
    missing = np.isnan(data[:, used, :]).any(axis=0).any(axis=0)
    assert result["frames"] == data.shape[2]
    assert result["frames_skipped"] == int(missing.sum()) > 0
    assert result["dropouts"]["GloveR1"] == int(np.isnan(data[:, used[3], :]).any(axis=0).sum())
    assert result["algebraic"]["n_dropped"] == result["frames_skipped"]
    assert all(np.isfinite(result["algebraic"]["radii"]))
    assert result["algebraic"]["rms"] > 0
    assert (in_tmp / "fig3.png").is_file()
    assert "missing" in captured.err  # the reader's drop-out warning is passed on
    # The glove covers too flat a patch to pin an ellipsoid down: the refinement keeps lowering
    # the distances by growing a radius, so it is reported as failed, never printed as a fit,
    # and the sphere is compared with the algebraic ellipsoid.
    assert result["refined"] is None
    assert "did not converge" in result["refine_error"]
    offset = np.linalg.norm(np.subtract(result["sphere"]["center"],
                                        result["algebraic"]["center"]))
    assert result["sphere_center_offset_m"] == pytest.approx(offset)


def test_text_output_names_the_dropouts(real_captures, in_tmp, capsys):
    path = real_captures / "kinematics_racing_full.c3d"
    assert main(["fit", str(path), "--forearm", "ForearmR1,ForearmR2,ForearmR3",
                 "--hand", "GloveR1", "--no-figure"]) == 0
    assert "drop-outs: GloveR1" in capsys.readouterr().out


def test_unknown_marker_and_missing_file_fail_with_a_message(repo, in_tmp, capsys):
    assert main(["fit", str(repo / "data" / "wrist_capture.csv"), "--hand", "nose",
                 "--no-figure"]) == 1
    assert "nose" in capsys.readouterr().err
    assert main(["fit", str(in_tmp / "nothing.c3d")]) == 1
    assert "nothing.c3d" in capsys.readouterr().err


def test_bad_options_are_command_line_errors(repo, in_tmp, capsys):
    capture = str(repo / "data" / "wrist_capture.csv")
    assert main(["fit", capture, "--forearm", "q1,q2"]) == 2
    assert "three different marker names" in capsys.readouterr().err
    assert main(["fit", capture, "--k", "big"]) == 2
    assert main(["fit", capture, "--figure", str(in_tmp / "no" / "such" / "f.png")]) == 1
    assert "does not exist" in capsys.readouterr().err


def test_k_search_option(repo, in_tmp, capsys):
    assert main(["fit", str(repo / "data" / "wrist_capture.csv"), "--k", "search", "--json",
                 "--no-figure"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["algebraic"]["k"] >= 4


def test_a_capture_in_the_wrong_units_is_fitted_with_a_warning(repo, in_tmp, capsys):
    from wristlib.capture import Capture, read_capture, write_capture

    book = read_capture(repo / "data" / "wrist_capture.csv")
    # Millimetre numbers in a file that says metres: a 110 m "wrist".
    wrong = Capture(book.time, {name: 1000 * book.marker(name) for name in book.names},
                    book.rate_hz, source_units="m")
    write_capture(in_tmp / "mm_as_m.csv", wrong)
    assert main(["fit", "mm_as_m.csv", "--no-figure", "--json"]) == 0
    captured = capsys.readouterr()
    assert "are the file's units (m) right?" in captured.err
    assert any("units" in note for note in json.loads(captured.out)["warnings"])


def test_a_hand_marker_that_does_not_move_is_named(repo, in_tmp, capsys):
    from wristlib.capture import Capture, read_capture, write_capture

    book = read_capture(repo / "data" / "wrist_capture.csv")
    # A fourth marker rigid with the forearm, 10 cm beyond q2: it is not on the hand. The first
    # 10 s of the capture: the forearm moves as much, and fitting the noise costs a sixth.
    first = slice(0, 600)
    q1, q2 = book.marker("q1")[first], book.marker("q2")[first]
    still = {**{name: book.marker(name)[first] for name in ("q1", "q2", "q3")},
             "p": q2 + (q2 - q1) / np.linalg.norm(q2 - q1, axis=1)[:, None] * 0.1}
    write_capture(in_tmp / "still.csv", Capture(book.time[first], still, book.rate_hz))
    assert main(["fit", "still.csv", "--no-figure"]) == 0
    assert "is 'p' on the hand?" in capsys.readouterr().err


def test_forearm_and_hand_markers_must_be_different(repo, in_tmp, capsys):
    data = str(repo / "data" / "wrist_capture.csv")
    assert main(["fit", data, "--forearm", "q1,q1,q2", "--no-figure"]) != 0
    assert "three different marker names" in capsys.readouterr().err
    assert main(["fit", data, "--hand", "q1", "--no-figure"]) != 0
    assert "one of the forearm markers" in capsys.readouterr().err


def test_fit_with_a_marker_set_needs_a_side_and_not_explicit_names(repo, in_tmp, capsys):
    csv = str(repo / "data" / "wrist_capture.csv")
    assert main(["fit", csv, "--markerset", "plugingait", "--no-figure"]) == 1
    assert "needs --side R or --side L" in capsys.readouterr().err
    assert main(["fit", csv, "--markerset", "plugingait", "--side", "R", "--hand", "p",
                 "--no-figure"]) == 1
    assert "not both" in capsys.readouterr().err
    assert main(["fit", csv, "--markerset", "plugingait", "--side", "R", "--no-figure"]) == 1
    assert "no marker 'RWRA' (q2)" in capsys.readouterr().err


@pytest.mark.parametrize(("name", "side"), [("biomechzoo_hockey_ti003.c3d", "R"),
                                            ("biomechzoo_hockey_ti003.c3d", "L"),
                                            ("kinematics_tennis_serve.c3d", "R")])
def test_real_arm_captures_fit_by_marker_set_with_a_refined_fit_or_the_reason(
        real_captures, in_tmp, capsys, name, side):
    status = main(["fit", "--markerset", "plugingait", "--side", side, "--no-figure",
                   str(real_captures / name)])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    out = captured.out
    assert "ellipsoid, algebraic (li-griffiths k=4)" in out
    assert f"markers: plugingait --side {side}: forearm " in out and f"{side}FIN (p)" in out
    assert ("ellipsoid, refined (orthogonal distance)" in out
            or ("why the data do not determine a refined ellipsoid" in out
                and "condition number" in out and "not identified" in out))
    if name.startswith("kinematics_tennis"):
        assert "Derrick:RFRM changes its distance" in captured.err  # before the fit's output


def test_json_names_the_markers_and_gives_the_diagnosis(real_captures, in_tmp, capsys):
    status = main(["fit", "--markerset", "plugingait", "--side", "L", "--no-figure", "--json",
                   str(real_captures / "biomechzoo_hockey_ti003.c3d")])
    assert status == 0
    result = json.loads(capsys.readouterr().out)
    assert result["forearm"] == ["LFRM", "LWRA", "LWRB"] and result["hand"] == "LFIN"
    assert result["mirrored"] is True and result["markerset"] == "plugingait"
    assert result["refined"] is None and "normal" in result["diagnosis"]["unidentified"]
    assert 0 < result["diagnosis"]["coverage"] < 0.1


def test_fit_takes_units_for_a_file_without_them(repo, in_tmp, capsys):
    text = (repo / "data" / "wrist_capture.csv").read_text()
    path = in_tmp / "nounits.csv"
    path.write_text(text.replace("# units: m\n", ""))
    assert main(["fit", str(path), "--no-figure"]) == 1
    assert "--units mm on the command line" in capsys.readouterr().err
    assert main(["fit", str(path), "--no-figure", "--units", "m"]) == 0
    assert "ellipsoid, refined (orthogonal distance)" in capsys.readouterr().out
