"""Shared fixtures: peers, the real third-party captures, deterministic hypothesis."""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

# nbformat imports jsonschema, whose format checkers import rfc3987_syntax, which builds ~40
# Earley parsers of the IRI grammar at import: about 1.7 s of CPU in every pytest worker. No
# test checks an "iri" format (nbformat validates without format checkers), so jsonschema is
# left to skip that one checker, as it does where the package is not installed. (`make unit`
# also runs with `-p no:nbval`: the nbval plugin would import nbformat before this file.)
sys.modules.setdefault("rfc3987_syntax", None)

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
    own tests and ``test_exercises_mistakes.py`` then share in one process. So are the modules
    of ``SHARED_GROUPS``, which share the fits of ``fit_each_capture_once``."""
    for item in items:
        if item.get_closest_marker("xdist_group") is None:
            module = item.nodeid.split("::")[0]
            if module.startswith("tests/book/test_exercises_"):
                module = "tests/book/test_exercises_*"
            item.add_marker(pytest.mark.xdist_group(SHARED_GROUPS.get(module, module)))
    if os.environ.get("PYTEST_XDIST_WORKER"):
        # The workers hand out the groups in this order (`make unit` turns off xdist's own
        # reordering, by the number of tests): the costliest first, so that no worker is
        # left with a long group at the end while the other has finished.
        rank = {name: i for i, name in enumerate(COSTLIEST_FIRST)}
        items.sort(key=lambda item: rank.get(_group(item), len(rank)))


#: Modules that run in the group of another, to share what it computes once per worker: the
#: OpenSim tests fit the captures that the tests of ``wristlib fit`` fit (the book's, the
#: hockey shot's both sides, the racing capture).
SHARED_GROUPS = {"tests/test_osim.py": "tests/test_fit_command.py"}


def _group(item) -> str:
    return item.get_closest_marker("xdist_group").args[0]


#: The groups of ``make unit`` by their CPU time, the costliest first (measured with one
#: process: `pytest tests --durations=120`); the others follow in the order of collection.
COSTLIEST_FIRST = (
    "tests/book/test_exercises_*",
    "student-edition-run",
    "tests/test_fit_intervals.py",
    "tests/test_fit_command.py",
    "student-nbval",
    "tests/test_compare_command.py",
    "tests/test_ik.py",
    "tests/test_evaluate.py",
    "tests/test_symbolic_joints.py",
    "student-grading",
    "tests/test_symbolic_jacobian.py",
    "tests/test_symbolic_lie.py",
    "student-toy-books",
    "tests/test_compare_data.py",
)


_FITS: dict = {}


@pytest.fixture(scope="module")
def fit_each_capture_once():
    """``wristlib.fit_command.fit_capture`` (the computation of ``wristlib fit``) computed once
    per worker for the same file (path, size and modification time) and the same options.

    The fit is deterministic, so a test of another output of a fit that an earlier test made
    (its text, its JSON, the OpenSim files written from it) reads that fit again instead of
    refining the same ellipsoid a second time; the command itself still runs in full."""
    import inspect

    from wristlib import fit_command

    real = fit_command.fit_capture
    signature = inspect.signature(real)

    def fit_capture(*args, **kwargs):
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        path = Path(bound.arguments.pop("path")).resolve()
        if not path.is_file():
            return real(*args, **kwargs)  # its own error for a file that is not there
        stat = path.stat()
        key = (str(path), stat.st_size, stat.st_mtime_ns, repr(sorted(bound.arguments.items())))
        if key not in _FITS:
            _FITS[key] = real(*args, **kwargs)
        return dict(_FITS[key])

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fit_command, "fit_capture", fit_capture)
        yield
