"""``wristlib compare``: held-out errors of the joint models from the command line."""

from __future__ import annotations

import json
import math

import pytest

from wristlib.cli import main

QUICK = "sphere,ellipsoid_k4,ellipsoid"


@pytest.fixture(scope="module")
def short(tmp_path_factory):
    """A 20 s capture at 30 Hz with its truth (and so its segments) beside it."""
    folder = tmp_path_factory.mktemp("compare")
    out = folder / "short.csv"
    assert main(["simulate", "--duration-s", "20", "--rate-hz", "30", str(out)]) == 0
    return out


def _json(capsys, argv):
    status = main(argv)
    captured = capsys.readouterr()
    assert status == 0, captured.err
    return json.loads(captured.out)


def test_json_has_the_contracted_schema(tmp_path, capsys):
    # 10 s at 12 Hz: short enough for the two-axis fit, the slow one, to run in seconds.
    tiny = tmp_path / "tiny.csv"
    assert main(["simulate", "--duration-s", "10", "--rate-hz", "12", str(tiny)]) == 0
    capsys.readouterr()
    result = _json(capsys, ["compare", str(tiny), "--json"])
    assert result["frames"] == 120
    assert [f["name"] for f in result["folds"]] == [
        "flexion_extension", "radial_ulnar_deviation", "circumduction"]
    assert sum(f["frames"] for f in result["folds"]) == 120
    assert set(result["models"]) == {"sphere", "ellipsoid_k4", "ellipsoid", "two_axis"}
    for name, model in result["models"].items():
        assert {"fit_rms", "heldout_rms", "heldout_rms_ci", "n_parameters"} <= set(model)
        assert model["n_parameters"] == (4 if name == "sphere" else 9)
        if model["heldout_rms"] is not None:
            low, high = model["heldout_rms_ci"]
            assert low <= model["heldout_rms"] <= high < 0.01  # metres, not millimetres


def test_without_a_truth_file_it_uses_five_blocks(short, tmp_path, capsys):
    lone = tmp_path / "lone.csv"
    lone.write_bytes(short.read_bytes())
    result = _json(capsys, ["compare", str(lone), "--models", "sphere", "--json"])
    assert [f["name"] for f in result["folds"]] == [f"block {i} of 5" for i in range(1, 6)]


def test_blocks_can_be_asked_for(short, capsys):
    result = _json(capsys, ["compare", str(short), "--folds", "4", "--models", QUICK, "--json"])
    assert len(result["folds"]) == 4


def test_segments_without_a_truth_file_is_an_error_that_says_so(short, tmp_path, capsys):
    lone = tmp_path / "lone.csv"
    lone.write_bytes(short.read_bytes())
    assert main(["compare", str(lone), "--folds", "segments", "--models", "sphere"]) == 1
    err = capsys.readouterr().err
    assert "segments" in err and "--folds K" in err


@pytest.mark.parametrize("argv", [["--folds", "1"], ["--folds", "many"], ["--models", "ball"]])
def test_bad_options_are_refused(short, capsys, argv):
    assert main(["compare", str(short), *argv]) == 2
    assert "--" in capsys.readouterr().err


def test_the_table_names_every_model_and_the_resampling(short, capsys):
    assert main(["compare", str(short), "--models", QUICK]) == 0
    out = capsys.readouterr().out
    for name in QUICK.split(","):
        assert name in out
    assert "1000 resamples of 1 s sub-blocks" in out


def test_the_parsers_model_names_are_the_evaluations():
    from wristlib.compare_command import MODEL_NAMES
    from wristlib.evaluate import MODELS

    assert MODEL_NAMES == tuple(MODELS)


def _finite_or_unidentified(model):
    """A model's numbers are finite, or it says which folds it could not fit, and why."""
    for key in ("fit_rms", "heldout_rms"):
        assert model[key] is None or math.isfinite(model[key]), (key, model)
    if model["heldout_rms"] is None:
        assert model["unidentified_folds"] == [f["name"] for f in model["folds"]]
        assert model["heldout_rms_ci"] is None
    else:
        low, high = model["heldout_rms_ci"]
        assert 0 < low <= model["heldout_rms"] <= high < 0.05  # metres, a wrist's scale
    for fold in model["folds"]:
        assert fold["identified"] or fold["reason"], fold
    if model["fit_rms"] is None:
        assert model["fit_error"]


def test_a_marker_set_on_the_hockey_shot(real_captures, capsys):
    # The two-axis fit is left out: on 702 frames it takes about a minute per side.
    hockey = real_captures / "biomechzoo_hockey_ti003.c3d"
    result = _json(capsys, ["compare", str(hockey), "--markerset", "plugingait", "--side", "R",
                            "--folds", "5", "--models", QUICK, "--json"])
    assert result["forearm"] == ["RFRM", "RWRA", "RWRB"] and result["hand"] == "RFIN"
    assert result["markerset"] == "plugingait" and result["mirrored"] is False
    assert "RFIN (p)" in result["markers"]
    assert [f["name"] for f in result["folds"]] == [f"block {i} of 5" for i in range(1, 6)]
    assert sum(f["frames"] for f in result["folds"]) == result["frames_used"] <= result["frames"]
    # The interval resamples one-second sub-blocks at the capture's own 240 Hz.
    assert result["resampling"]["block_frames"] == 240
    assert set(result["models"]) == set(QUICK.split(","))
    for model in result["models"].values():
        _finite_or_unidentified(model)
    # The sphere is always determined by a patch this size: it must be scored on every block.
    assert result["models"]["sphere"]["unidentified_folds"] == []


def test_a_left_side_is_mirrored_and_said_so(real_captures, capsys):
    hockey = real_captures / "biomechzoo_hockey_ti003.c3d"
    result = _json(capsys, ["compare", str(hockey), "--markerset", "plugingait", "--side", "L",
                            "--folds", "3", "--models", "sphere,ellipsoid_k4", "--json"])
    assert result["forearm"] == ["LFRM", "LWRA", "LWRB"] and result["mirrored"] is True
    for model in result["models"].values():
        _finite_or_unidentified(model)


def test_the_table_names_the_markers(real_captures, capsys):
    hockey = real_captures / "biomechzoo_hockey_ti003.c3d"
    assert main(["compare", str(hockey), "--markerset", "plugingait", "--side", "R",
                 "--folds", "3", "--models", "sphere"]) == 0
    out = capsys.readouterr().out
    assert "markers: plugingait --side R: forearm RFRM (q1)" in out and "RFIN (p)" in out


def test_a_marker_set_needs_a_side_and_excludes_explicit_markers(short, capsys):
    assert main(["compare", str(short), "--markerset", "plugingait", "--models", "sphere"]) == 1
    assert "--side" in capsys.readouterr().err
    assert main(["compare", str(short), "--markerset", "plugingait", "--side", "R", "--hand",
                 "p", "--models", "sphere"]) == 1
    assert "not both" in capsys.readouterr().err


def test_a_marker_set_the_capture_lacks_is_named(short, capsys):
    assert main(["compare", str(short), "--markerset", "plugingait", "--side", "R",
                 "--models", "sphere"]) == 1
    err = capsys.readouterr().err
    assert "marker set plugingait --side R: no marker" in err


def test_units_are_passed_to_the_reader(short, capsys):
    metres = _json(capsys, ["compare", str(short), "--folds", "3", "--models", "sphere",
                            "--json"])
    assert metres["models"]["sphere"]["heldout_rms"] is not None
    assert main(["compare", str(short), "--units", "furlong", "--models", "sphere"]) == 1
    assert "furlong" in capsys.readouterr().err
