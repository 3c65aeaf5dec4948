"""The instructors' table of run times, in words (book/_ext/run_times.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "book" / "_ext"))
from run_times import HEADER, outcome, run_time, run_time_table  # noqa: E402


def test_a_chapter_that_ran_says_so_in_words():
    assert outcome({"succeeded": True, "error": None}) == "ran"


def test_a_chapter_that_failed_names_the_error_it_stopped_at():
    error = "Traceback (most recent call last):\n  ...\nValueError: bad radii"
    assert outcome({"succeeded": False, "error": error}) == "failed: ValueError: bad radii"
    assert outcome({"succeeded": False, "error": None}) == "failed"


@pytest.mark.parametrize(("seconds", "text"), [(9.384, "9.4"), (0.04, "0.0"), (None, "–")])
def test_run_time_in_seconds(seconds, text):
    assert run_time({"runtime": seconds}) == text


def test_the_table_has_no_method_column_and_no_symbols():
    metadata = {"book/capture": {"exec_data": {"succeeded": True, "runtime": 9.38,
                                               "method": "cache", "mtime": 0, "error": None}},
                "book/intro": {}}
    table = run_time_table("book/instructors", metadata)
    text = table.astext()
    assert HEADER == ("Chapter", "Run time (s)", "Result")
    assert "cache" not in text and "✅" not in text and "❌" not in text
    assert "9.4" in text and "ran" in text
    assert len(list(table.findall(lambda node: node.tagname == "row"))) == 2  # header + capture
