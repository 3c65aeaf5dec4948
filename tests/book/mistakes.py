"""The common wrong answers of the exercises, as each chapter's test module lists them.

Every ``tests/book/test_exercises_<chapter>.py`` defines ``MISTAKES``, a list of
:class:`Wrong`: a check, a plausible wrong answer to it, a fragment of the message that must
name the mistake, and the right answer, which the message must not give away.
``test_exercises_mistakes.py`` holds every check function to at least two of them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

#: The width of a reader's notebook column; the messages wrap to it.
WIDTH = 79


@dataclass
class Wrong:
    """One recognised wrong answer: ``check(*args, **kwargs)`` must fail naming it."""

    check: Callable
    says: str
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)
    right: object = None

    def __repr__(self) -> str:
        return f"{self.check.__name__}: {self.says}"


def wrong(check: Callable, says: str, *args, right=None, **kwargs) -> Wrong:
    """A :class:`Wrong` answer to ``check``, ``check(*args, **kwargs)``."""
    return Wrong(check, says, args, kwargs, right)


def flat(message: str) -> str:
    """The message on one line, as a reader reads it past the wrapping."""
    return " ".join(message.split())
