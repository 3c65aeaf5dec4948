"""The coverage study of the fit's intervals (wristlib.coverage) and its stored run in data/."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wristlib.coverage import capture_hits, coverage_study


@pytest.fixture(scope="module")
def stored(repo):
    return json.loads((repo / "data" / "coverage_study.json").read_text(encoding="utf-8"))


def test_the_stored_study_is_what_its_captures_say(stored):
    assert stored["n_captures"] == len(stored["captures"]) == 100
    done = [c for c in stored["captures"] if c["error"] is None]
    assert stored["n_failed"] == 100 - len(done)
    for key in ("radii", "center"):
        hits = np.array([c[key] for c in done], dtype=float)
        np.testing.assert_allclose(stored["coverage"][key]["rate"], hits.mean(axis=0))


@pytest.mark.parametrize("index", [0, 1, 2])
def test_rerunning_a_capture_of_the_study_gives_the_stored_hits(stored, index):
    """A small part of the study, rerun: each capture's hits are deterministic."""
    record = stored["captures"][index]
    assert capture_hits(record["seed"], stored["level"], stored["method"]) == record


def test_the_study_reports_rates_with_their_sampling_error():
    study = coverage_study(n_captures=2, first_seed=10_000)
    rate = np.array(study["coverage"]["radii"]["rate"])
    np.testing.assert_allclose(study["coverage"]["radii"]["standard_error"],
                               np.sqrt(rate * (1 - rate) / 2))


def test_a_bad_study_size_is_refused():
    with pytest.raises(ValueError, match="n_captures"):
        coverage_study(n_captures=0)


def test_the_documented_command_writes_a_study(repo, tmp_path, capsys):
    from wristlib.cli import main

    assert "wristlib coverage data/coverage_study.json" in (repo / "data" / "README.md").read_text()
    out = tmp_path / "study.json"
    assert main(["coverage", str(out), "--captures", "1"]) == 0
    study = json.loads(out.read_text())
    assert study["n_captures"] == 1 and "radii:" in capsys.readouterr().out
