"""Feedback for the self-check cells of the exercises.

A check recognises the usual mistakes of its exercise and names them (:class:`Mistake`); it
never prints the solution, nor how far off an answer is (for an answer of zeros that would be
the solution itself). An answer that is right to the digits the chapter prints is accepted;
one rounded further is told how many digits are needed.

Both failures are ``AssertionError`` subclasses, so a self-check cell fails under ``pytest
--nbval-lax`` and nbgrader (the cell's output is still an error, with its name and message).
Their messages are wrapped to the 79 columns a reader sees. IPython shows them without the
check's source code: it prints what an exception's ``_render_traceback_`` returns instead of
the frames (``__tracebackhide__`` would not do: IPython never hides the frame that raised).
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ExerciseNotDone",
    "ExerciseWrong",
    "Mistake",
    "require_answer",
    "require_array",
    "require_number",
    "require_close",
    "entries",
    "passed",
]

#: The column a reader's notebook shows, and the width messages are wrapped to.
WIDTH = 79


def _wrap(text: str, prefix: int) -> str:
    """``text`` in lines of at most :data:`WIDTH` columns, the first after ``prefix`` columns
    (IPython prints ``ExerciseWrong: `` before it); each paragraph (``\\n``) on a new line."""
    # code in backticks is never broken: its spaces become no-break spaces while wrapping
    text = re.sub(r"`[^`]*`", lambda m: m.group(0).replace(" ", "\u00a0"), text)
    lines = []
    for paragraph in text.split("\n"):
        indent = " " * (prefix if not lines else 0)
        wrapped = textwrap.wrap(paragraph, WIDTH, initial_indent=indent,
                                break_long_words=False, break_on_hyphens=False)
        lines.extend(wrapped or [""])
    lines[0] = lines[0][prefix:]
    return "\n".join(lines).replace("\u00a0", " ")


class _Feedback(AssertionError):
    """A self-check's failure: IPython shows its message only, not the check's code."""

    def _render_traceback_(self) -> list[str]:
        return [f"{type(self).__name__}: {self}"]


class ExerciseNotDone(_Feedback):
    """The answer is still the student edition's stub (``...``): no hint before an attempt."""

    def __init__(self, name: str):
        self.name = name
        super().__init__(_wrap(f"`{name}` is not answered yet: replace `...` with your answer, "
                               f"run your cell, then this one.", len(type(self).__name__) + 2))


class ExerciseWrong(_Feedback):
    """The answer is there but wrong: what is wrong, then a hint (never the recipe).

    Parameters
    ----------
    message : str
        What is wrong, as a sentence; for a recognised mistake, which mistake.
    hint : str, optional
        Where to look; printed on its own line after ``Hint:``.
    mistake : str, optional
        A short name of the recognised mistake (``"degrees"``, ``"transposed"``, …); ``None``
        when the check only knows that the answer is wrong.
    """

    def __init__(self, message: str, hint: str | None = None, *, mistake: str | None = None):
        self.mistake = mistake
        self.hint = hint
        text = message if not hint else f"{message}\nHint: {hint}"
        super().__init__(_wrap(text, len(type(self).__name__) + 2))


@dataclass(frozen=True)
class Mistake:
    """A common wrong answer of an exercise: its value and the message that names it."""

    name: str
    value: object
    message: str
    hint: str | None = None


def require_answer(value, name: str, hint: str | None = None):
    """Raise :class:`ExerciseNotDone` while ``value`` is the stub ``...`` (or ``None``).

    ``hint`` is accepted for the callers' convenience and not shown: the hint follows a wrong
    attempt, not a missing one.
    """
    if value is Ellipsis or value is None:
        raise ExerciseNotDone(name)
    return value


def require_number(value, name: str, hint: str | None = None, unit: str = "") -> float:
    """The answer as one finite float (``unit`` named in the message), or :class:`ExerciseWrong`."""
    require_answer(value, name)
    in_unit = f" in {unit}" if unit else ""
    try:
        number = float(np.asarray(value, dtype=float).item())
    except (TypeError, ValueError):
        raise ExerciseWrong(f"`{name}` should be one number{in_unit}, not "
                            f"{type(value).__name__}.", hint, mistake="type") from None
    if not np.isfinite(number):
        raise ExerciseWrong(f"`{name}` is NaN or infinite.", hint, mistake="not finite")
    return number


def require_array(value, name: str, shape: tuple[int, ...], hint: str | None = None
                  ) -> np.ndarray:
    """The answer as a finite float array of ``shape``, or :class:`ExerciseWrong` saying why not."""
    require_answer(value, name)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ExerciseWrong(f"`{name}` should be numbers, not {type(value).__name__}.", hint,
                            mistake="type") from None
    if array.shape != tuple(shape):
        if array.size == int(np.prod(shape)) and array.size > 1:
            raise ExerciseWrong(f"`{name}` has the right numbers of entries but the shape "
                                f"{array.shape}; it should have the shape {tuple(shape)}.",
                                hint, mistake="shape")
        raise ExerciseWrong(f"`{name}` should have the shape {tuple(shape)}, not "
                            f"{array.shape}.", hint, mistake="shape")
    if not np.all(np.isfinite(array)):
        raise ExerciseWrong(f"`{name}` contains NaN or infinity.", hint, mistake="not finite")
    return array


def _decimals(scale: float, digits: int) -> int:
    """Decimal places that keep ``digits`` significant digits of a number of size ``scale``."""
    return digits - 1 - int(np.floor(np.log10(scale))) if scale > 0 else digits


def _rounded_to(array: np.ndarray) -> int | None:
    """The fewest decimal places (up to 15) the answer is written with, if it is rounded."""
    for n in range(16):
        if np.all(np.abs(array - np.round(array, n)) <= 1e-12 * np.maximum(1.0, np.abs(array))):
            return n
    return None


def matches(array, expected, *, atol: float = 0.0, digits: int | None = None) -> bool:
    """Whether ``array`` is ``expected`` within ``atol`` or to ``digits`` significant digits
    (of the largest entry), i.e. is it rounded to that many or more; shapes must agree."""
    array = np.asarray(array, dtype=float)
    expected = np.asarray(expected, dtype=float)
    if array.shape != expected.shape:
        return False
    tol = float(atol)
    scale = float(np.max(np.abs(expected))) if expected.size else 0.0
    if digits is not None and scale > 0:
        tol = max(tol, 0.5 * 10.0 ** -_decimals(scale, digits))
    return bool(np.all(np.abs(array - expected) <= tol * (1 + 1e-9) + 1e-15 * scale))


def entries(mask: np.ndarray, name: str, labels=None) -> tuple[str, bool]:
    """The entries where ``mask`` holds, as a reader would write them (```x[0, 2]` and
    `x[1, 1]```, or by ``labels``, or "every entry of `x`"), and whether that is one thing."""
    mask = np.asarray(mask, dtype=bool)
    if mask.ndim == 0 or mask.size == 1:
        return f"`{name}`", True
    if mask.all() and (labels is None or mask.size > 4):
        return f"every entry of `{name}`", True
    if labels is not None:
        named = [str(labels[i]) for i in np.flatnonzero(mask.ravel())]
    else:
        named = [f"`{name}[{', '.join(str(int(i)) for i in index)}]`"
                 for index in np.argwhere(mask)]
    if len(named) > 4:
        named = [*named[:3], f"{len(named) - 3} more"]
    text = named[0] if len(named) == 1 else ", ".join(named[:-1]) + " and " + named[-1]
    return text, len(named) == 1


def require_close(value, expected, name: str, hint: str | None = None, *, atol: float = 1e-8,
                  rtol: float = 1e-6, what: str = "value", digits: int | None = None,
                  mistakes=(), labels=None) -> np.ndarray:
    """Compare with the expected result without revealing it.

    Accepted within ``atol + rtol |expected|`` or, with ``digits``, when right to that many
    significant digits. Else each of ``mistakes`` (:class:`Mistake`) is tried and the first the
    answer matches is named; a rounded answer is told the digits it needs; otherwise the
    message names the entries that are off and whether they are too large or too small.
    """
    expected = np.asarray(expected, dtype=float)
    array = require_array(value, name, expected.shape, hint)
    close = np.abs(array - expected) <= atol + rtol * np.abs(expected)
    if np.all(close) or matches(array, expected, atol=atol, digits=digits):
        return array
    for mistake in mistakes:
        if matches(array, mistake.value, atol=atol + rtol * float(np.max(np.abs(
                np.asarray(mistake.value, dtype=float)), initial=0.0)), digits=digits):
            raise ExerciseWrong(mistake.message, mistake.hint or hint, mistake=mistake.name)
    shown = name if " " in name else f"`{name}`"
    places = _rounded_to(array)
    scale = float(np.max(np.abs(expected)))
    # a rounded answer keeps at least one significant digit: 0 for 0.0004 is just wrong
    if (places is not None and scale > 0 and places >= _decimals(scale, 1)
            and np.allclose(np.round(expected, places), array, rtol=0, atol=1e-12 * scale)):
        tol = atol + rtol * scale
        need = digits or (max(1, int(np.ceil(np.log10(scale / tol)))) if tol > 0 else 15)
        raise ExerciseWrong(f"{shown} is rounded too far: give at least {need} significant "
                            f"digits, or keep the value you computed.", mistake="rounded")
    high = ~close & (array > expected)
    low = ~close & (array < expected)
    parts = []
    for mask, side in ((high, "large"), (low, "small")):
        if mask.any():
            text, one = entries(mask, name, labels)
            parts.append(f"{text} {'is' if one else 'are'} too {side}")
    if array.size == 1:
        side = "large" if high.any() else "small"
        raise ExerciseWrong(f"{shown} is too {side}.", hint)
    subject = shown if shown.startswith("`") else shown[0].upper() + shown[1:]
    verb = "are" if " " in name else "is"
    raise ExerciseWrong(f"{subject} {verb} not the right {what}: {'; '.join(parts)}.", hint)


def passed(message: str) -> None:
    """Print the confirmation of a correct answer, wrapped to the reader's column."""
    print(_wrap(f"Correct: {message}", 0))
