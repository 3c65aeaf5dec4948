"""The argument checks of wristlib._checks and the error classes of wristlib.errors."""

from __future__ import annotations

import numpy as np
import pytest

from wristlib import _checks as checks
from wristlib import errors
from wristlib.errors import WristlibError


def test_every_error_is_a_value_error_and_every_warning_a_user_warning():
    for name in errors.__all__:
        cls = getattr(errors, name)
        base = WristlibError if name.endswith("Error") else errors.WristlibWarning
        assert issubclass(cls, base), name
    assert issubclass(WristlibError, ValueError)
    assert issubclass(errors.WristlibWarning, UserWarning)


def test_real_array_refuses_complex_and_text():
    assert checks.real_array([1, 2], "x", "metres").dtype == float
    with pytest.raises(WristlibError, match="x must be real .*metres"):
        checks.real_array([1 + 1j], "x", "metres")
    with pytest.raises(WristlibError, match="x must be an array of numbers"):
        checks.real_array(["a"], "x", "metres")


def test_points_needs_the_last_axis_and_finite_values():
    assert checks.points(np.zeros((4, 3)), "p").shape == (4, 3)
    with pytest.raises(WristlibError, match=r"p must have shape \(\.\.\., 3\).*\(4, 2\)"):
        checks.points(np.zeros((4, 2)), "p")
    with pytest.raises(WristlibError, match="NaN or infinity .1 of 3"):
        checks.points([np.nan, 0, 0], "p")
    assert np.isnan(checks.points([np.nan, 0, 0], "p", nan=True)).any()
    with pytest.raises(WristlibError, match="infinite .*use NaN"):
        checks.points([np.inf, 0, 0], "p", nan=True)


def test_shaped_checks_trailing_and_leading_axes():
    assert checks.shaped(np.zeros((5, 4, 4)), (4, 4), "G", "poses").shape == (5, 4, 4)
    with pytest.raises(WristlibError, match=r"G must have shape \(\.\.\., 4, 4\)"):
        checks.shaped(np.zeros((4, 3)), (4, 4), "G", "poses")
    with pytest.raises(WristlibError, match=r"c must have shape \(3,\)"):
        checks.shaped(np.zeros((2, 3)), (3,), "c", "a centre", leading=0)
    with pytest.raises(WristlibError, match=r"r must have shape \(n, 2\)"):
        checks.shaped(np.zeros(2), (2,), "r", "ranges", leading=1)


@pytest.mark.parametrize("bad", [True, "2", None, [1.0], np.nan, np.inf, 1j])
def test_number_refuses_what_is_not_one_finite_number(bad):
    with pytest.raises(WristlibError, match="rate must be a finite number .hertz"):
        checks.number(bad, "rate", "hertz")


def test_positive_zero_is_allowed_only_when_asked():
    assert checks.positive(np.float32(2), "r", "metres") == 2.0
    with pytest.raises(WristlibError, match="r must be a finite number > 0"):
        checks.positive(0, "r", "metres")
    assert checks.positive(0, "r", "metres", zero=True) == 0.0
    with pytest.raises(WristlibError, match=">= 0"):
        checks.positive(-1e-9, "r", "metres", zero=True)


def test_count_refuses_bools_and_floats():
    assert checks.count(np.int64(3), "n") == 3
    assert checks.is_count(3) and not checks.is_count(True) and not checks.is_count(3.0)
    for bad in (True, 3.0, -1):
        with pytest.raises(WristlibError, match="n must be an integer >= 0"):
            checks.count(bad, "n")
    with pytest.raises(WristlibError, match="from 1 to 7"):
        checks.count(8, "n", minimum=1, maximum=7)


def test_choice_lists_the_options():
    assert checks.choice("warn", "on", ("warn", "raise")) == "warn"
    with pytest.raises(WristlibError, match="on must be one of 'warn', 'raise'; got 'x'"):
        checks.choice("x", "on", ("warn", "raise"))
    with pytest.raises(WristlibError, match="must be one of"):
        checks.choice([1], "on", {"warn"})  # unhashable: refused, not a TypeError


def test_rotation_refuses_reflections_and_shears():
    c, s = np.cos(0.3), np.sin(0.3)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert checks.rotation(np.stack([R, R.T]), "R").shape == (2, 3, 3)
    with pytest.raises(WristlibError, match="right-handed"):
        checks.rotation(np.diag([1.0, 1.0, -1.0]), "R")
    with pytest.raises(WristlibError, match="orthonormal"):
        checks.rotation(np.diag([1.0, 1.0, 1.001]), "R")


def test_joint_names_what_is_missing():
    class Half:
        dof = 2

    with pytest.raises(WristlibError, match="which has no G"):
        checks.joint(Half(), "joint", ("dof", "G"))
    with pytest.raises(WristlibError, match="the class Half itself"):
        checks.joint(Half, "joint", ("dof",))
    Half.dof = True
    with pytest.raises(WristlibError, match="dof must be a positive integer"):
        checks.joint(Half(), "joint", ("dof",))


def test_mapping_refuses_a_list():
    with pytest.raises(WristlibError, match="mapping of label to metres"):
        checks.mapping([1], "m", "metres")


def test_require_raises_the_given_class_with_the_given_message_only_when_false():
    checks.require(True, "never raised")
    with pytest.raises(WristlibError, match="^the frame rate must be positive$") as raised:
        checks.require(False, "the frame rate must be positive")
    assert type(raised.value) is WristlibError
    with pytest.raises(errors.FileFormatError, match="line 3: expected 7 fields"):
        checks.require(np.False_, "line 3: expected 7 fields", errors.FileFormatError)


def test_lengths_needs_the_exact_shape_and_positive_entries():
    assert checks.lengths([0.11, 0.08, 0.06], (3,), "radii").tolist() == [0.11, 0.08, 0.06]
    with pytest.raises(WristlibError, match=r"radii must be positive \(> 0\)"):
        checks.lengths([0.11, 0.0, 0.06], (3,), "radii")
    with pytest.raises(WristlibError, match=r"offsets must be positive \(> 0\)"):
        checks.lengths([-1.0, 1.0], (2,), "offsets")
    with pytest.raises(WristlibError, match="radii"):
        checks.lengths([[0.11, 0.08, 0.06]], (3,), "radii")


def test_broadcast_names_the_shapes_that_do_not_fit():
    assert checks.broadcast(q=(5,), targets=(1,)) == (5,)
    with pytest.raises(WristlibError, match=r"q \(5,\), targets \(4,\)"):
        checks.broadcast(q=(5,), targets=(4,))
