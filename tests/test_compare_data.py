"""The stored comparisons of data/ (``compare_*.json``): made by the commands data/README.md gives.

The two-axis fit takes minutes per fold, so the test regenerates the part of each file that
takes seconds — the sphere and both ellipsoids, every fold and interval — and compares it with
the stored file; of the two-axis model it checks that the stored record is complete.
"""

from __future__ import annotations

import json
import re
import shlex

import numpy as np
import pytest

from wristlib.cli import main

FAST = ("sphere", "ellipsoid_k4", "ellipsoid")
COMMAND = re.compile(r"^wristlib compare (.+) --json > (data/compare_\S+\.json)$", re.MULTILINE)


def _documented(repo) -> list[tuple[list[str], str]]:
    text = (repo / "data" / "README.md").read_text(encoding="utf-8")
    return [(shlex.split(args), out) for args, out in COMMAND.findall(text)]


def test_readme_documents_one_command_per_stored_comparison(repo):
    documented = sorted(out for _, out in _documented(repo))
    stored = sorted(f"data/{p.name}" for p in (repo / "data").glob("compare_*.json"))
    assert documented == stored and len(stored) == 4, (documented, stored)


def _close(made, shipped, where):
    """Equal structure, and floats equal to a picometre or nine digits.

    The fits converge to the rounding of their own arithmetic (``xtol=1e-14``); another
    machine's BLAS rounds differently and moves a fitted surface by about 1e-14 m, which is
    already 1e-10 of a held-out RMS of 0.3 mm, so twelve digits would be a machine's digits.
    """
    if isinstance(shipped, dict):
        assert made.keys() == shipped.keys(), where
        for key in shipped:
            _close(made[key], shipped[key], f"{where}.{key}")
    elif isinstance(shipped, list):
        assert len(made) == len(shipped), where
        for i, (a, b) in enumerate(zip(made, shipped, strict=True)):
            _close(a, b, f"{where}[{i}]")
    elif isinstance(shipped, float):
        assert made == pytest.approx(shipped, rel=1e-9, abs=1e-12), where
    else:
        assert made == shipped, where


@pytest.mark.parametrize("index", range(4))
def test_stored_comparison_is_what_its_command_makes(repo, monkeypatch, capsys, index):
    commands = sorted(_documented(repo), key=lambda c: c[1])
    argv, out = commands[index]
    monkeypatch.chdir(repo)  # the commands are run from the repository's root
    assert main(["compare", *argv, "--json", "--models", ",".join(FAST)]) == 0
    made = json.loads(capsys.readouterr().out)
    shipped = json.loads((repo / out).read_text(encoding="utf-8"))
    for key in ("capture", "forearm", "hand", "frames", "frames_used", "folds", "resampling"):
        _close(made[key], shipped[key], key)
    for model in FAST:
        _close(made["models"][model], shipped["models"][model], model)
    two_axis = shipped["models"]["two_axis"]
    assert two_axis.keys() == made["models"]["sphere"].keys()
    assert two_axis["n_parameters"] == 9
    assert len(two_axis["folds"]) == len(shipped["folds"])
    identified = [f for f in two_axis["folds"] if f["identified"]]
    assert [f["name"] for f in two_axis["folds"] if not f["identified"]] == (
        two_axis["unidentified_folds"])
    if identified:  # the pooled score is the frames' RMS over the identified folds
        pooled = np.sqrt(sum(f["frames"] * f["heldout_rms"] ** 2 for f in identified)
                         / sum(f["frames"] for f in identified))
        assert two_axis["heldout_rms"] == pytest.approx(pooled, rel=1e-9)
        low, high = two_axis["heldout_rms_ci"]
        assert low <= two_axis["heldout_rms"] <= high
    else:
        assert two_axis["heldout_rms"] is None and two_axis["heldout_rms_ci"] is None
