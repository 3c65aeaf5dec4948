"""The coverage study of the fit's intervals (wristlib.coverage) and its stored run in data/."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wristlib.coverage import WristlibError, coverage_study, load_study

#: The sampling error of a rate over 100 captures when the true coverage is 95 %.
SAMPLING_ERROR_AT_95 = np.sqrt(0.95 * 0.05 / 100)


@pytest.fixture(scope="module")
def stored(repo):
    return load_study(repo / "data" / "coverage_study.json")


def test_the_stored_study_is_what_its_captures_say(stored):
    assert stored["n_captures"] == len(stored["captures"]) == 100
    assert stored["correct_bias"] is True and stored["method"] == "jacobian"
    done = [c for c in stored["captures"] if c["error"] is None]
    assert stored["n_failed"] == 100 - len(done)
    for key in ("radii", "center"):
        hits = np.array([c[key] for c in done], dtype=float)
        z = np.array([c[f"{key}_z"] for c in done])
        np.testing.assert_allclose(stored["coverage"][key]["rate"], hits.mean(axis=0))
        np.testing.assert_allclose(stored["coverage"][key]["mean_z"], z.mean(axis=0))
        # a hit is a z-score inside ±1.96
        np.testing.assert_array_equal(hits, np.abs(z) <= 1.959964 + 1e-4)


def test_the_stored_coverage_is_95_percent_within_its_sampling_error(stored):
    """The uncorrected interval held the shortest radius in 84 of 100 (data/README.md): more
    than 4 sampling errors short. The bias-corrected one must be within 3 of 95 %, and its
    z-scores centred (the bias left) within 3 of their standard errors of the mean."""
    for key in ("radii", "center"):
        summary = stored["coverage"][key]
        assert np.all(np.abs(np.array(summary["rate"]) - 0.95) < 3 * SAMPLING_ERROR_AT_95), key
        assert np.all(np.abs(summary["mean_z"]) < 3 * np.array(summary["sd_z"]) / 10), key


def test_a_bad_study_is_refused():
    with pytest.raises(ValueError, match="n_captures"):
        coverage_study(n_captures=0)
    with pytest.raises(ValueError, match="level"):
        coverage_study(n_captures=1, level=95)
    with pytest.raises(ValueError, match="method"):
        coverage_study(n_captures=1, method="profile")


def test_a_study_file_that_is_not_one_says_so(tmp_path):
    with pytest.raises(WristlibError, match="wristlib coverage"):
        load_study(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(WristlibError, match="not JSON"):
        load_study(tmp_path / "bad.json")
    (tmp_path / "other.json").write_text(json.dumps({"level": 0.95}))
    with pytest.raises(WristlibError, match="lacks captures, coverage, n_captures"):
        load_study(tmp_path / "other.json")


@pytest.mark.slow
def test_the_documented_command_writes_a_study_whose_captures_are_the_stored_ones(
        stored, repo, tmp_path, capsys):
    """The command on two captures; they are the first two of the stored study (its seeds
    and settings are the command's defaults), so this is also a small part of the study,
    rerun: each capture's hits and z-scores are deterministic."""
    from wristlib.cli import main

    assert "wristlib coverage data/coverage_study.json" in (repo / "data" / "README.md").read_text()
    out = tmp_path / "study.json"
    assert main(["coverage", str(out), "--captures", "2"]) == 0
    study = load_study(out)
    assert study["n_captures"] == 2 and "radii:" in capsys.readouterr().out
    rate = np.array(study["coverage"]["radii"]["rate"])
    np.testing.assert_allclose(study["coverage"]["radii"]["standard_error"],
                               np.sqrt(rate * (1 - rate) / 2))
    settings = ("level", "method", "correct_bias", "first_seed")
    assert {k: study[k] for k in settings} == {k: stored[k] for k in settings}
    for again, record in zip(study["captures"], stored["captures"][:2], strict=True):
        assert {k: again[k] for k in ("seed", "radii", "center", "error")} == \
            {k: record[k] for k in ("seed", "radii", "center", "error")}
        for key in ("radii_z", "center_z"):
            np.testing.assert_allclose(again[key], record[key], atol=2e-3)
