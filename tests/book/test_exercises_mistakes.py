"""Every exercise's self-check recognises at least two common mistakes and names each one.

The wrong answers are listed per chapter (``MISTAKES`` in ``test_exercises_<chapter>.py``);
this test is parametrised over every check function ``_support.exercises`` exports, so a new
check without two recognised wrong answers fails here. A recognised mistake is one the check
names (``ExerciseWrong.mistake``), not its fallback "is not the right ..." message.
"""

from __future__ import annotations

import importlib
from pathlib import Path

import _support.exercises as exercises
import numpy as np
import pytest
from _support.exercises import ExerciseWrong
from answer_leaks import leaks
from mistakes import WIDTH, flat

HERE = Path(__file__).resolve().parent
CHECKS = sorted(name for name in exercises.__all__ if name.startswith("check_"))


def _registry() -> dict[str, list]:
    found: dict[str, list] = {}
    for path in sorted(HERE.glob("test_exercises_*.py")):
        if path.stem == Path(__file__).stem:
            continue
        for item in getattr(importlib.import_module(path.stem), "MISTAKES", ()):
            found.setdefault(item.check.__name__, []).append(item)
    return found


REGISTRY = _registry()
LISTED = [item for name in CHECKS for item in REGISTRY.get(name, [])]


@pytest.mark.parametrize("name", CHECKS)
def test_every_check_recognises_two_mistakes(name):
    listed = REGISTRY.get(name, [])
    assert len(listed) >= 2, (f"{name} has {len(listed)} listed wrong answers; list at least "
                              f"two it recognises in MISTAKES of its chapter's test module")
    named = set()
    for item in listed:
        with pytest.raises(ExerciseWrong) as info:
            item.check(*item.args, **item.kwargs)
        named.add(info.value.mistake)
    assert None not in named, f"{name}: a listed wrong answer gets the fallback message"
    assert len(named) >= 2, f"{name}: its listed wrong answers name only the mistake {named}"


@pytest.mark.parametrize("item", LISTED, ids=repr)
def test_a_mistake_is_named_without_giving_the_answer(item):
    with pytest.raises(ExerciseWrong) as info:
        item.check(*item.args, **item.kwargs)
    message = str(info.value)
    assert info.value.mistake is not None, f"not recognised: {message}"
    assert item.says in flat(message), message
    if item.right is not None:
        assert not leaks(message, item.right), message
    first = f"{type(info.value).__name__}: {message}".splitlines()
    assert all(len(line) <= WIDTH for line in first), message
    assert "Hint: Hint" not in message and not message.rstrip().endswith("Hint:")


def test_every_listed_check_is_exported():
    unknown = sorted(set(REGISTRY) - set(CHECKS))
    assert not unknown, f"MISTAKES lists checks that _support.exercises does not export: {unknown}"


def test_messages_wrap_and_keep_code_whole():
    from _support.exercises.feedback import _wrap

    text = _wrap("word " * 40 + "`a long[0, 1] name` " * 5, len("ExerciseWrong: "))
    lines = ("ExerciseWrong: " + text).splitlines()
    assert all(len(line) <= WIDTH for line in lines)
    assert all(line.count("`") % 2 == 0 for line in lines), "a backticked name was split"


def test_ipython_shows_the_message_only():
    error = ExerciseWrong("`x` is in degrees.", "radians.", mistake="degrees")
    assert error._render_traceback_() == [
        "ExerciseWrong: `x` is in degrees.\nHint: radians."]


def test_not_done_carries_no_hint():
    with pytest.raises(exercises.ExerciseNotDone) as info:
        exercises.check_rodrigues(...)
    assert "Hint" not in str(info.value) and "not answered yet" in str(info.value)


def test_an_answer_to_the_printed_digits_is_accepted_and_a_rounder_one_told_the_digits():
    from _support.exercises.feedback import require_close

    expected = 0.000550925
    require_close(0.0005509, expected, "x", atol=0, rtol=1e-9, digits=4)
    with pytest.raises(ExerciseWrong, match="at least 4 significant digits") as info:
        require_close(0.00055, expected, "x", atol=0, rtol=1e-9, digits=4)
    assert info.value.mistake == "rounded"
    with pytest.raises(ExerciseWrong, match="too small"):
        require_close(0.0005501, expected, "x", atol=0, rtol=1e-9, digits=4)
    with pytest.raises(ExerciseWrong, match="too small") as info:
        require_close(0.0, expected, "x", atol=0, rtol=1e-9, digits=4)
    assert info.value.mistake is None, "0 is not the answer rounded: it says nothing of it"


def test_entries_read_as_a_sentence():
    from _support.exercises.feedback import require_close

    with pytest.raises(ExerciseWrong) as info:
        require_close([1.0, 2.0, 3.0], [0.0, 0.0, 0.0], "v")
    assert "every entry of `v` is too large" in flat(str(info.value))
    with pytest.raises(ExerciseWrong) as info:
        require_close(np.eye(2) * [1, 2], np.eye(2), "M")
    assert "`M[1, 1]` is too large" in flat(str(info.value))


def test_a_kernel_shows_the_message_and_no_code_and_still_fails_the_cell():
    """What a reader sees: the error output is the message alone (no frame of the check's
    source), and it is still an error output, which nbval and nbgrader count as a failure."""
    import nbformat
    from nbclient import NotebookClient

    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell(
        "import numpy as np\nfrom _support.exercises import check_rodrigues\n"
        "check_rodrigues(np.eye(3) * 2)")]
    NotebookClient(notebook, timeout=120, allow_errors=True,
                   resources={"metadata": {"path": str(HERE.parents[1] / "book")}}).execute()
    errors = [o for o in notebook.cells[0].outputs if o.output_type == "error"]
    assert len(errors) == 1 and errors[0].ename == "ExerciseWrong"
    shown = "\n".join(errors[0].traceback)
    assert shown == f"ExerciseWrong: {errors[0].evalue}"
    assert "raise" not in shown and "feedback.py" not in shown
