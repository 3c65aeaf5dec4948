"""The argument checks of wristlib: one function per kind of argument.

A public function calls these once, on entry, and then works on what they return through
unchecked private kernels. Each raises :class:`~wristlib.errors.WristlibError` with a message
that names the argument (``name``), says what it holds (``what``, e.g. ``"positions in
metres"``) and what was given, so that the caller's message needs no more than that.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .errors import WristlibError


def real_array(x, name: str, what: str) -> np.ndarray:
    """``x`` as a float array (any shape), or a WristlibError naming ``name`` and ``what``.

    Complex input is refused before the cast: NumPy would drop the imaginary part with only a
    ``ComplexWarning``, turning a wrong input into a wrong answer.
    """
    if type(x) is np.ndarray and x.dtype == np.float64:  # the common case, kept cheap
        return x
    try:
        a = np.asarray(x)
        real = a.dtype.kind != "c"
        if real:
            a = np.asarray(x if a.dtype.kind in "USO" else a, dtype=float)
    except (TypeError, ValueError) as err:
        raise WristlibError(f"{name} must be an array of numbers ({what}); got "
                            f"{type(x).__name__}: {err}") from None
    require(real, f"{name} must be real ({what}); got complex numbers. Pass the real part "
            f"explicitly if the imaginary one is only rounding.")
    return a


def _finite(a: np.ndarray, name: str, what: str, nan: bool) -> np.ndarray:
    """``a`` if its entries are finite (NaN allowed with ``nan``: a missing value)."""
    if nan:
        require(not np.isinf(a).any(), f"{name} contains infinite values ({what}); use NaN for "
                f"a missing one")
    elif not np.isfinite(a).all():
        bad = int(np.count_nonzero(~np.isfinite(a)))
        raise WristlibError(f"{name} contains NaN or infinity ({bad} of {a.size} values; "
                            f"{what}); it must be finite: drop or fill the missing values first")
    return a


def points(x, name: str, what: str = "positions in metres", *, nan: bool = False) -> np.ndarray:
    """``x`` as a float array of points in space, shape ``(..., 3)``, all finite.

    Parameters
    ----------
    x : array_like, shape (..., 3)
    name, what : str
        The argument's name and what it holds, for the message.
    nan : bool
        Allow NaN (a missing marker); infinity is refused either way.
    """
    return shaped(x, (3,), name, f"x, y, z: {what}", nan=nan)


def shaped(x, trailing: tuple[int, ...], name: str, what: str, *, leading: int | None = None,
           nan: bool = False) -> np.ndarray:
    """``x`` as a finite float array whose last axes are ``trailing``.

    Parameters
    ----------
    trailing : tuple of int
        The shape of the last axes, e.g. ``(4, 4)`` for poses; ``()`` for scalars.
    leading : int, optional
        How many axes may come before them: ``0`` for exactly ``trailing``; any by default.
    nan : bool
        Allow NaN (infinity is refused either way).
    """
    a = real_array(x, name, what)
    k = len(trailing)
    ok = a.ndim >= k and a.shape[a.ndim - k:] == tuple(trailing) and (
        leading is None or a.ndim == k + leading)
    if not ok:
        dims = (["..."] if leading is None else ["n"] * leading) + [str(t) for t in trailing]
        want = "(" + ", ".join(dims) + ("," if len(dims) == 1 else "") + ")"
        raise WristlibError(f"{name} must have shape {want} ({what}); got shape {a.shape}")
    return _finite(a, name, what, nan)


def number(value, name: str, what: str) -> float:
    """``value`` as one finite float; bools, strings, None and arrays are refused."""
    return positive(value, name, what, zero=None)


def positive(value, name: str, what: str, *, zero: bool | None = False) -> float:
    """``value`` as one finite float ``> 0`` (``>= 0`` with ``zero``; any with ``zero=None``).

    Bools, strings, None, complex numbers and arrays are refused.
    """
    result = np.nan
    if not isinstance(value, str | bytes | bool | np.bool_ | complex | None) \
            and np.ndim(value) == 0:
        try:
            result = float(value)
        except (TypeError, ValueError):
            pass  # refused just below, as NaN is
    if not (np.isfinite(result) and (zero is None or result > 0 or (zero and result == 0))):
        bound = {None: "", True: " >= 0", False: " > 0"}[zero]
        raise WristlibError(f"{name} must be a finite number{bound} ({what}); got "
                            f"{type(value).__name__} {value!r}")
    return result


def is_count(value) -> bool:
    """Whether ``value`` is a Python or NumPy integer but not a bool (True would pass as 1)."""
    return isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)


def count(value, name: str, what: str = "a count", *, minimum: int = 0,
          maximum: int | None = None) -> int:
    """``value`` as an int in ``[minimum, maximum]``; floats and bools are refused."""
    bounds = f">= {minimum}" if maximum is None else f"from {minimum} to {maximum}"
    require(is_count(value) and minimum <= value <= (value if maximum is None else maximum),
            f"{name} must be an integer {bounds} ({what}); got {type(value).__name__} {value!r}")
    return int(value)


def choice(value, name: str, options):
    """``value`` if it is one of ``options``, else a WristlibError listing them."""
    try:
        known = value in options
    except TypeError:  # an unhashable value asked of a set or mapping
        known = False
    if not known:
        listed = ", ".join(repr(o) for o in options)
        raise WristlibError(f"{name} must be one of {listed}; got {value!r}")
    return value


def rotation(x, name: str, what: str = "a rotation matrix", *, atol: float = 1e-9,
             rtol: float = 1e-5) -> np.ndarray:
    """``x`` as rotation matrices, shape ``(..., 3, 3)``: orthonormal, determinant +1.

    ``|RᵀR − I|`` may reach ``atol`` off the diagonal and ``atol + rtol`` on it: the defaults
    let through a rotation computed in float64, e.g. from an eigen-decomposition, but not a
    matrix that merely looks like one; :mod:`wristlib.lie` passes its own ``atol`` and
    ``rtol=0``. A batch names the index of its first bad matrix.
    """
    R = shaped(x, (3, 3), name, what)
    error = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3)) - rtol * np.eye(3)
    off = np.max(error, axis=(-2, -1))
    det = np.linalg.det(R)
    bad = (off > atol) | (det <= 0)
    if np.any(bad):
        first = np.unravel_index(int(np.argmax(bad)), bad.shape) if bad.ndim else ()
        where = f" (first at index {tuple(int(i) for i in first)})" if bad.ndim else ""
        raise WristlibError(
            f"{name} is not a rotation matrix{where} ({what}): max |RᵀR − I| = "
            f"{float(np.max(off)):.3g} (allowed {atol:g}), det = {float(det[first]):.6g}. A "
            f"rotation is orthonormal and right-handed (det +1): orthonormalise it (e.g. by "
            f"SVD), flip one column of a reflection, or raise atol if it is only slightly off.")
    return R


def mapping(value, name: str, what: str) -> Mapping:
    """``value`` if it is a mapping of labels to ``what``, else a WristlibError."""
    require(isinstance(value, Mapping), f"{name} must be a mapping of label to {what}, e.g. "
            f"{{'ellipsoid': ...}}; got {type(value).__name__}")
    return value


def joint(value, name: str, needs: tuple[str, ...]) -> int:
    """The ``dof`` of a joint object (any object with the attributes ``needs``, ``dof`` first).

    For the modules that take the joints of :mod:`wristlib.joints` by duck typing.
    """
    if isinstance(value, type):
        raise WristlibError(f"{name} must be a joint object, e.g. {value.__name__}(...) with "
                            f"its parameters; got the class {value.__name__} itself")
    missing = [attr for attr in needs if not hasattr(value, attr)]
    require(not missing, f"{name} must be a joint of wristlib.joints (with {', '.join(needs)}); "
            f"got {type(value).__name__}, which has no {', '.join(missing)}")
    require(is_count(value.dof) and value.dof >= 1, f"{name}.dof must be a positive integer (the "
            f"number of joint variables); got {value.dof!r}")
    return int(value.dof)


def require(condition, message: str, error: type[WristlibError] = WristlibError) -> None:
    """Raise ``error(message)`` unless ``condition``: a check whose message is its own.

    ``message`` says what is wrong and what to do; ``error`` is a subclass of WristlibError
    that a caller would catch separately (a malformed file: FileFormatError).
    """
    if not condition:
        raise error(message)


def lengths(x, shape: tuple[int, ...], name: str, what: str = "lengths in metres") -> np.ndarray:
    """``x`` as a finite float array of exactly ``shape``, every entry ``> 0``."""
    a = shaped(x, shape, name, what, leading=0)
    require(np.all(a > 0), f"{name} must be positive (> 0) ({what}); got {a.tolist()}. A zero "
            "or negative length describes no curve or surface (from a failed fit?)")
    return a


def broadcast(**leading: tuple[int, ...]) -> tuple[int, ...]:
    """The broadcast of the named leading (frame) shapes, or a WristlibError naming them."""
    try:
        return np.broadcast_shapes(*leading.values())
    except ValueError:
        shapes = ", ".join(f"{name} {shape}" for name, shape in leading.items())
        raise WristlibError(f"the leading (frame) shapes do not broadcast: {shapes}. Give one "
                            f"entry per frame in each, or a single one for all frames.") from None
