"""Shared fixtures: peers, the real third-party captures, deterministic hypothesis."""

from __future__ import annotations

import importlib
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parents[1]
REAL_CAPTURES = REPO.parent / "shared" / "real-captures"

# Derandomised so that the same checkout gives the same run; no deadline because CI machines
# are shared and a slow example is not a failure of the property.
settings.register_profile(
    "wristlib",
    derandomize=True,
    deadline=None,
    max_examples=100,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("wristlib")


def _missing(reason: str):
    """Skip on a reader's machine, fail in CI where every optional part must be present."""
    if os.environ.get("CI"):
        pytest.fail(f"{reason} (CI is set, so this is a failure, not a skip)")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def peer():
    """Import a peer library by name, or skip (fail in CI) with the reason."""

    def _import(name: str):
        try:
            return importlib.import_module(name)
        except ImportError as err:  # pragma: no cover - depends on the machine
            _missing(f"peer {name!r} is not installed ({err}); pip install -e '.[peers]'")

    return _import


@pytest.fixture(scope="session")
def real_captures() -> Path:
    """The folder of real third-party captures beside the repository (never copied in)."""
    if not REAL_CAPTURES.is_dir():
        _missing(f"real captures not found at {REAL_CAPTURES}")
    return REAL_CAPTURES


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    """Under pytest-xdist (``make unit`` runs ``-n 2 --dist loadgroup``) a test module runs on
    one worker, so that its module-scoped fixtures (simulated captures, fits, the student
    edition) are computed once, as without xdist; a module may split off a slow part into a
    group of its own (``@pytest.mark.xdist_group``) so that two slow parts can run side by side.
    Without xdist the marks do nothing.

    The exercises' test modules are one group: the self-checks keep what they compute in
    ``functools.lru_cache`` (the fair test's intervals, the hollow captures), which the checks'
    own tests and ``test_exercises_mistakes.py`` then share in one process."""
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            module = item.nodeid.split("::")[0]
            if module.startswith("tests/book/test_exercises_"):
                module = "tests/book/test_exercises_*"
            item.add_marker(pytest.mark.xdist_group(module))
