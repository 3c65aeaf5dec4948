"""Feedback for the self-check cells of the exercises.

A check says what is wrong and gives a hint; it never prints the solution. Both failures are
``AssertionError`` subclasses, so a self-check cell fails under ``pytest --nbval-lax``.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ExerciseNotDone",
    "ExerciseWrong",
    "require_answer",
    "require_array",
    "require_number",
    "require_close",
    "passed",
]


class ExerciseNotDone(AssertionError):
    """The answer is still the student edition's stub (``...``)."""


class ExerciseWrong(AssertionError):
    """The answer is there but wrong; the message says how and hints at why."""


def require_answer(value, name: str, hint: str):
    """Raise :class:`ExerciseNotDone` while ``value`` is the stub ``...`` (or ``None``)."""
    if value is Ellipsis or value is None:
        raise ExerciseNotDone(f"`{name}` is not answered yet: replace `...` with your answer. "
                              f"Hint: {hint}")
    return value


def require_number(value, name: str, hint: str, unit: str = "") -> float:
    """The answer as one float (``unit`` named in the message), or :class:`ExerciseWrong`."""
    require_answer(value, name, hint)
    try:
        return float(value)
    except (TypeError, ValueError):
        in_unit = f" in {unit}" if unit else ""
        raise ExerciseWrong(f"`{name}` should be one number{in_unit}. Hint: {hint}") from None


def require_array(value, name: str, shape: tuple[int, ...], hint: str) -> np.ndarray:
    """The answer as a float array of ``shape``, or :class:`ExerciseWrong` saying why not."""
    require_answer(value, name, hint)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise ExerciseWrong(f"`{name}` should be numbers, got {type(value).__name__} ({err}). "
                            f"Hint: {hint}") from None
    if array.shape != tuple(shape):
        raise ExerciseWrong(f"`{name}` should have shape {tuple(shape)}, got {array.shape}. "
                            f"Hint: {hint}")
    if not np.all(np.isfinite(array)):
        raise ExerciseWrong(f"`{name}` contains NaN or infinity. Hint: {hint}")
    return array


def require_close(value, expected, name: str, hint: str, *, atol: float = 1e-8,
                  rtol: float = 1e-6, what: str = "value") -> np.ndarray:
    """Compare with the expected result without revealing it: report only how far off it is."""
    expected = np.asarray(expected, dtype=float)
    array = require_array(value, name, expected.shape, hint)
    close = np.isclose(array, expected, atol=atol, rtol=rtol)
    if not np.all(close):
        # Say where and in which direction, not by how much: the size of the error of an
        # answer of zeros would be the solution itself.
        wrong = np.argwhere(~close)
        if array.ndim == 0:
            where = "it is " + ("too large" if array > expected else "too small")
        else:
            shown = [tuple(int(i) for i in index) for index in wrong[:4]]
            where = f"{len(wrong)} of {array.size} entries are off, e.g. at {shown}"
        raise ExerciseWrong(f"`{name}` is not the right {what}: {where}. Hint: {hint}")
    return array


def passed(message: str) -> None:
    """Print the confirmation of a correct answer."""
    print(f"Correct: {message}")
