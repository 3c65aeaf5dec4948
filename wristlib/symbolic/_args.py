"""The argument checks of the SymPy twins: matrices of a shape, symbols, rigid transforms.

Each raises :class:`~wristlib.errors.WristlibError` (a ``ValueError``) naming the argument and
what it must be; the public functions call them once, on entry.
"""

from __future__ import annotations

import sympy as sp

from ..errors import WristlibError

__all__ = ["WristlibError", "matrix", "symbols", "rigid", "pose"]


def matrix(x, shape: tuple[int, int], name: str) -> sp.Matrix:
    """``x`` as a ``sympy.Matrix`` of ``shape``; a row is taken for a column vector."""
    rows, cols = shape
    m = None
    if not isinstance(x, str | bytes):  # sp.Matrix("abc") is a TypeError, not three symbols
        try:
            m = sp.Matrix(x)
        except (TypeError, ValueError, sp.SympifyError):
            pass
    if m is not None and cols == 1 and m.shape == (1, rows):
        m = m.T
    if m is None or m.shape != shape:
        what = f"a {rows}-vector" if cols == 1 else f"a {rows}x{cols} matrix"
        got = repr(x) if m is None else f"a matrix of shape {m.shape}"
        raise WristlibError(f"{name} must be {what} of numbers or SymPy expressions (symbols "
                            f"from sp.symbols(...)); got {got}.")
    return m


def symbols(x, name: str, what: str, *, many: bool = True, minimum: int = 1) -> list:
    """``x`` as a list of SymPy symbols: one symbol, or with ``many`` a sequence of them."""
    try:
        values = [x] if isinstance(x, sp.Symbol) or not many else list(x)
    except TypeError:
        values = [x]
    if len(values) < minimum or not all(isinstance(s, sp.Symbol) for s in values):
        raise WristlibError(f"{name} must be {what}; got {x!r}.")
    return values


def _near(e, value, tol: float) -> bool:
    return bool(e.is_number and abs(complex(sp.N(e)) - value) <= tol)


def rigid(G: sp.Matrix, name: str) -> sp.Matrix:
    """``G`` (3x3 or 4x4) if it is a rotation or a rigid transform as far as can be decided.

    A 4x4 ``G`` needs the last row [0, 0, 0, 1] of eq. (9). A rotation block of numbers must
    be orthonormal with determinant +1 (to 1e-9, for floats), as the numeric ``wristlib.lie``
    demands; a symbolic one is taken as given (deciding it would need a simplification).
    """
    R = G[:3, :3]
    wrong = []
    # Not G[3, :] == [0, 0, 0, 1]: SymPy's Float(0.0) does not equal the Integer 0, so a pose
    # converted from NumPy would fail that.
    if G.shape == (4, 4) and not all(_near(e, v, 1e-12) or (e - v).is_zero
                                     for e, v in zip(G[3, :], (0, 0, 0, 1), strict=True)):
        wrong.append(f"its last row must be [0, 0, 0, 1] of eq. (9), got {list(G[3, :])}")
    if all(e.is_number for e in R):
        off = max(abs(complex(sp.N(e))) for e in R.T * R - sp.eye(3))
        det = complex(sp.N(R.det())).real
        if off > 1e-9 or det <= 0:
            wrong.append(f"{'its rotation block' if G.shape == (4, 4) else 'it'} is not a "
                         f"rotation: max |R^T R - I| = {off:.3g}, det = {det:.6g}, where a "
                         f"rotation is orthonormal with det +1")
    if wrong:
        raise WristlibError(f"{name} is not a rigid transform: {'; '.join(wrong)}.")
    return G


def pose(G, name: str) -> sp.Matrix:
    """``G`` as a 4x4 ``sympy.Matrix`` that is a rigid transform (see :func:`rigid`)."""
    return rigid(matrix(G, (4, 4), name), name)
