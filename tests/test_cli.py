"""The wristlib command line: simulate, info, and the wiring of fit."""

from __future__ import annotations

import subprocess
import sys
import types

import numpy as np
import pytest

import wristlib
from wristlib.capture import read_capture
from wristlib.cli import main, truth_path_for
from wristlib.synth import load_truth


def test_simulate_writes_a_capture_and_its_truth(tmp_path, capsys):
    out = tmp_path / "short.trc"
    status = main(["simulate", "--duration-s", "5", "--rate-hz", "100", "--noise-mm", "0",
                   "--dropout-fraction", "0.1", "--seed", "3", str(out)])
    assert status == 0
    assert "500 frames at 100 Hz" in capsys.readouterr().out
    with pytest.warns(UserWarning):
        capture = read_capture(out)
    truth = load_truth(truth_path_for(out))
    assert capture.n_frames == truth.n_frames == 500 and truth.seed == 3
    assert truth.noise_m == 0 and truth.dropout_fraction == 0.1
    assert capture.dropouts()["p"] == 50


def test_simulate_options_are_converted_to_si(tmp_path):
    out = tmp_path / "s.csv"
    truth_file = tmp_path / "elsewhere.json"
    assert main(["simulate", "--duration-s", "2", "--noise-mm", "0.5", "--soft-tissue-mm", "3",
                 "--depression-depth-mm", "2", "--depression-width-deg", "10",
                 "--forearm-motion", "0", "--truth", str(truth_file), str(out)]) == 0
    truth = load_truth(truth_file)
    assert truth.noise_m == pytest.approx(5e-4) and truth.soft_tissue_m == pytest.approx(3e-3)
    assert truth.depression_depth_m == pytest.approx(2e-3)
    assert truth.depression_width_rad == pytest.approx(np.deg2rad(10))
    assert truth.forearm_motion == 0 and not truth_path_for(out).exists()


def test_simulate_refuses_bad_values_with_a_message(tmp_path, capsys):
    assert main(["simulate", "--noise-mm", "-1", str(tmp_path / "x.csv")]) == 1
    assert "noise_m must be" in capsys.readouterr().err
    assert main(["simulate", str(tmp_path / "x.xlsx")]) == 1
    assert "unknown capture format" in capsys.readouterr().err
    assert main(["simulate", str(tmp_path / "no" / "x.csv")]) == 1
    assert "does not exist" in capsys.readouterr().err
    assert main(["simulate", "--noise-mm", "lots", str(tmp_path / "x.csv")]) == 2


def test_info_describes_the_books_capture(repo, capsys):
    assert main(["info", str(repo / "data" / "wrist_capture.csv")]) == 0
    out = capsys.readouterr().out
    for text in ("frames: 3600", "rate: 60 Hz", "units: m", "q1: complete", "p: complete",
                 "drop-outs: 0 of 14400"):
        assert text in out


def test_info_reports_dropouts_and_warnings(tmp_path, capsys):
    out = tmp_path / "gappy.trc"
    main(["simulate", "--duration-s", "2", "--dropout-fraction", "0.25", str(out)])
    capsys.readouterr()
    assert main(["info", str(out)]) == 0
    captured = capsys.readouterr()
    assert "p: 30 missing frame(s) (25.0 %)" in captured.out
    assert "wristlib: warning:" in captured.err and "kept as NaN" in captured.err


def test_info_on_a_missing_or_broken_file_fails_clearly(tmp_path, capsys):
    assert main(["info", str(tmp_path / "none.c3d")]) == 1
    assert "no capture file" in capsys.readouterr().err
    bad = tmp_path / "bad.csv"
    bad.write_text("# rate_hz: 60\ntime,a_x,a_y,a_z\n0,1,2,3\n")
    assert main(["info", str(bad)]) == 1
    assert "units" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys):
    assert main([]) == 2
    assert main(["dance"]) == 2
    assert main(["--help"]) == 0
    assert "simulate" in capsys.readouterr().out


def test_fit_without_its_module_says_so(monkeypatch, capsys):
    monkeypatch.delattr(wristlib, "fit_command", raising=False)
    monkeypatch.setitem(sys.modules, "wristlib.fit_command", None)  # import fails
    assert main(["fit", "data/wrist_capture.csv"]) == 1
    assert "'fit' command is not available" in capsys.readouterr().err


def test_fit_is_wired_to_fit_command(monkeypatch):
    calls = {}
    fake = types.ModuleType("wristlib.fit_command")

    def add_arguments(parser):
        parser.add_argument("file")
        parser.add_argument("--k", type=float, default=4)

    def run(args):
        calls["args"] = args
        return 7

    fake.add_arguments, fake.run = add_arguments, run
    monkeypatch.setitem(sys.modules, "wristlib.fit_command", fake)
    monkeypatch.setattr(wristlib, "fit_command", fake, raising=False)
    assert main(["fit", "c.csv", "--k", "3"]) == 7
    assert calls["args"].file == "c.csv" and calls["args"].k == 3


def test_the_module_runs_as_a_program(repo):
    result = subprocess.run([sys.executable, "-m", "wristlib.cli", "info",
                             str(repo / "data" / "wrist_capture.csv")],
                            capture_output=True, text=True, check=False, timeout=60)
    assert result.returncode == 0 and "frames: 3600" in result.stdout


def test_simulate_refuses_a_truth_at_the_capture_path_writing_nothing(tmp_path, capsys):
    out = tmp_path / "a.csv"
    assert main(["simulate", "--duration-s", "1", "--truth", str(out), str(out)]) == 1
    assert "is the output capture itself" in capsys.readouterr().err
    assert not out.exists()
    # The same file spelt differently is still the same file.
    other = tmp_path / "sub" / ".." / "a.csv"
    (tmp_path / "sub").mkdir()
    assert main(["simulate", "--duration-s", "1", "--truth", str(other), str(out)]) == 1
    assert not out.exists()


def test_simulate_checks_the_truth_folder_before_writing_anything(tmp_path, capsys):
    out = tmp_path / "a.csv"
    truth = tmp_path / "nodir" / "t.json"
    assert main(["simulate", "--duration-s", "1", "--truth", str(truth), str(out)]) == 1
    assert f"the folder {truth.parent} of --truth does not exist" in capsys.readouterr().err
    assert not out.exists()


def _fake_fit(monkeypatch, run):
    fake = types.ModuleType("wristlib.fit_command")
    fake.add_arguments = lambda parser: parser.add_argument("file")
    fake.run = run
    monkeypatch.setitem(sys.modules, "wristlib.fit_command", fake)
    monkeypatch.setattr(wristlib, "fit_command", fake, raising=False)


def test_warnings_are_printed_before_the_error_they_explain(monkeypatch, capsys):
    import warnings

    from wristlib.errors import DropoutWarning

    def run(args):
        warnings.warn("forearm markers are coincident in 3600 frame(s)", DropoutWarning,
                      stacklevel=1)
        raise ValueError("got 0 points after dropping 3600 rows")

    _fake_fit(monkeypatch, run)
    assert main(["fit", "c.csv"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == ["wristlib: warning: forearm markers are coincident in 3600 frame(s)",
                   "wristlib: error: got 0 points after dropping 3600 rows"]


def test_running_out_of_memory_is_an_error_message_not_a_traceback(monkeypatch, capsys):
    def run(args):
        raise MemoryError("Unable to allocate 447. GiB")

    _fake_fit(monkeypatch, run)
    assert main(["fit", "c.csv"]) == 1
    assert "not enough memory for this request (Unable to allocate" in capsys.readouterr().err


def test_info_names_the_marker_sets_a_file_matches(real_captures, capsys):
    from wristlib.cli import main

    assert main(["info", str(real_captures / "qualisys_walk.c3d")]) == 0
    out = capsys.readouterr().out
    assert "isb --side R: forearm R_WAND4 (q1), R_RSP (q2), R_UHE (q3); hand R_HM2 (p)" in out
    assert "isb --side L:" in out and "plugingait" not in out.split("marker sets:")[1]


def test_info_takes_units_for_a_file_without_them(tmp_path, capsys):
    from wristlib.capture import Capture, write_capture
    from wristlib.cli import main

    path = write_capture(tmp_path / "c.csv", Capture([0.0, 0.1], {"a": [[1, 2, 3], [1, 2, 4]]}, 10),
                         units="mm")
    path.write_text(path.read_text().replace("# units: mm\n", ""))
    assert main(["info", str(path)]) == 1
    assert "--units mm on the command line" in capsys.readouterr().err
    assert main(["info", str(path), "--units", "mm"]) == 0
    out = capsys.readouterr().out
    assert "units: mm in the file" in out and "marker sets: none of the known ones" in out
