"""Self-check functions for the book's exercises, one submodule per chapter.

Every public name of every submodule (its ``__all__``) is re-exported here, so a chapter writes
``from _support.exercises import check_rodrigues``.
"""

from __future__ import annotations

import importlib
import pkgutil

from .feedback import ExerciseNotDone, ExerciseWrong

__all__ = ["ExerciseNotDone", "ExerciseWrong"]

for _module_info in pkgutil.iter_modules(__path__):
    if _module_info.name == "feedback" or _module_info.name.startswith("_"):
        continue
    _module = importlib.import_module(f"{__name__}.{_module_info.name}")
    for _name in getattr(_module, "__all__", ()):
        globals()[_name] = getattr(_module, _name)
        __all__.append(_name)
