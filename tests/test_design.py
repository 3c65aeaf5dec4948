"""The design chart (wristlib.design): interval widths of the radii against the protocol."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest

from wristlib import design
from wristlib.design import DesignError, design_chart, load_chart, protocol_halfwidths

KEYS = ("flexion_span_deg", "deviation_span_deg", "circumduction", "noise_mm")


@pytest.fixture(scope="module")
def stored(repo):
    return load_chart(repo / "data" / "design_chart.json")


def test_the_stored_chart_has_the_documented_schema(stored, repo):
    assert set(stored) == {"grid", "rows", "command", "seed"}
    assert stored["command"] == "wristlib design data/design_chart.json"
    assert stored["command"] in (repo / "data" / "README.md").read_text()
    assert stored["grid"]["circumduction"] == [True, False]
    product = list(itertools.product(*(stored["grid"][k] for k in KEYS)))
    assert [tuple(r[k] for k in KEYS) for r in stored["rows"]] == product
    for row in stored["rows"]:
        assert set(row) == set(KEYS) | {"radii_halfwidth_mm", "captures"}
        assert (row["radii_halfwidth_mm"] is None) == (row["captures"] == 0)


def test_the_widest_protocol_knows_the_radii_best(stored):
    """More motion and less noise, narrower intervals: the widest protocol with
    circumduction at the paper's noise is narrower than the narrowest one that fits."""
    fitted = [r for r in stored["rows"] if r["captures"]]
    best = min(fitted, key=lambda r: r["radii_halfwidth_mm"][0])
    assert best["flexion_span_deg"] == 140 and best["noise_mm"] == 0.2
    assert best["circumduction"] is True


@pytest.mark.slow
@pytest.mark.parametrize("index", [0, 104])
def test_recomputing_a_row_gives_the_stored_one(stored, index):
    """Row 0 (40° of flexion, 20° of deviation: not fitted) and row 104 (140°, 40°, with
    circumduction, 0.2 mm: the narrowest intervals of the grid)."""
    again = design_chart(stored["grid"], captures=stored["rows"][index]["captures"] or 1,
                         seed=stored["seed"], rows=[index])["rows"][0]
    row = stored["rows"][index]
    assert {k: again[k] for k in (*KEYS, "captures")} == {k: row[k] for k in (*KEYS, "captures")}
    if row["radii_halfwidth_mm"] is None:
        assert again["radii_halfwidth_mm"] is None
    else:
        np.testing.assert_allclose(again["radii_halfwidth_mm"], row["radii_halfwidth_mm"],
                                   rtol=1e-6)


@pytest.mark.slow
def test_the_widths_grow_with_the_noise_like_the_noise():
    """The same capture (same seed, so the same noise pattern) at twice the noise: in the
    linear regime the interval is twice as wide."""
    low = protocol_halfwidths(130, 40, True, 0.1, seed=7)["radii_halfwidth_mm"]
    high = protocol_halfwidths(130, 40, True, 0.2, seed=7)["radii_halfwidth_mm"]
    np.testing.assert_allclose(np.array(high) / np.array(low), 2.0, rtol=0.1)


def test_a_protocol_the_data_cannot_fit_is_reported_not_averaged():
    result = protocol_halfwidths(40, 20, False, 2.0)
    assert result["radii_halfwidth_mm"] is None and result["captures"] == 0
    assert result["errors"] and "ellipsoid" in result["errors"][0]


@pytest.mark.parametrize(("args", "message"), [
    ((0, 40, True, 0.2), "flexion_span_deg"),
    ((130, 400, True, 0.2), "deviation_span_deg"),
    ((130, 40, "yes", 0.2), "circumduction"),
    ((130, 40, True, 200), "noise_mm"),
    ((130, 40, True, "x"), "noise_mm"),
])
def test_bad_protocols_are_refused(args, message):
    with pytest.raises(DesignError, match=message):
        protocol_halfwidths(*args)


def test_bad_grids_and_files_are_refused(tmp_path):
    with pytest.raises(DesignError, match="keys"):
        design_chart({"flexion_span_deg": [90]})
    with pytest.raises(DesignError, match="wristlib design"):
        load_chart(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("[")
    with pytest.raises(DesignError, match="not JSON"):
        load_chart(tmp_path / "bad.json")
    (tmp_path / "other.json").write_text(json.dumps({"grid": {}, "rows": []}))
    with pytest.raises(DesignError, match="exactly the keys"):
        load_chart(tmp_path / "other.json")


def test_the_command_writes_a_chart_the_loader_reads(tmp_path, monkeypatch, capsys):
    from wristlib.cli import main

    monkeypatch.setattr(design, "DEFAULT_GRID", {"flexion_span_deg": [130.0],
                                                 "deviation_span_deg": [40.0],
                                                 "circumduction": [True],
                                                 "noise_mm": [0.2]})
    out = tmp_path / "chart.json"
    assert main(["design", str(out), "--seed", "5"]) == 0
    chart = load_chart(out)
    assert chart["command"] == f"wristlib design {out} --seed 5" and chart["seed"] == 5
    assert chart["rows"][0]["captures"] == 1 and "1 protocols" in capsys.readouterr().out
    assert main(["design", str(tmp_path / "no" / "chart.json")]) == 1
