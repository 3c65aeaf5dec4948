"""SymPy twins of :mod:`wristlib.fit`: conics, quadrics, their design vectors and constraints.

The chapters derive the fits from these: the quadric of eq. (2), the split of eqs. (3)–(4)
into a design vector and a coefficient vector, the constraint matrix of eqs. (6)–(7) and the
identity ``a^T C a = kJ - I^2`` behind Li and Griffiths' ellipsoid-specific fit, and the same
for Fitzgibbon's ellipse (``a^T C a = 4ac - b^2``). Everything is a ``sympy`` expression or
``sympy.Matrix`` (column vectors), built from the given symbols or from default ones.
"""

from __future__ import annotations

import sympy as sp

from ._args import WristlibError, matrix

__all__ = [
    "QUADRIC_SYMBOLS", "CONIC_SYMBOLS",
    "coefficient_vector", "design_vector", "quadric", "quadric_matrix", "constraint_matrix",
    "invariants", "ellipsoid_constraint", "constraint_in_eigenvalues", "constraint_in_radii",
    "conic_coefficient_vector", "conic_design_vector", "conic", "ellipse_constraint_matrix",
]

#: The coefficients of eq. (2), in the order of eq. (3): a, b, c, f, g, h, p, q, r, d.
QUADRIC_SYMBOLS = sp.symbols("a b c f g h p q r d", real=True)
#: Fitzgibbon's conic coefficients: a x^2 + b xy + c y^2 + d x + e y + f.
CONIC_SYMBOLS = sp.symbols("a b c d e f", real=True)


def _coefficients(coefficients, n: int, default) -> sp.Matrix:
    return matrix(list(default if coefficients is None else coefficients), (n, 1),
                  "coefficients")


def _three(values, name: str) -> list:
    """Three numbers or expressions (the three eigenvalues, the three radii)."""
    three = list(values) if hasattr(values, "__iter__") and not isinstance(values, str) else []
    if len(three) != 3:
        raise WristlibError(f"{name} must be three numbers or SymPy expressions; got "
                            f"{values!r}.")
    return three


def coefficient_vector(coefficients=None) -> sp.Matrix:
    """The coefficient vector ``a = [a, b, c, f, g, h, p, q, r, d]^T`` of eq. (3), 10x1."""
    return _coefficients(coefficients, 10, QUADRIC_SYMBOLS)


def design_vector(x, y, z) -> sp.Matrix:
    """The design vector ``x = [x^2, y^2, z^2, 2yz, 2xz, 2xy, 2x, 2y, 2z, 1]^T``, eq. (3)."""
    return sp.Matrix([x**2, y**2, z**2, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z,
                      1])


def quadric(x, y, z, coefficients=None) -> sp.Expr:
    """The quadric ``F(x, y, z)`` of eq. (2)."""
    # a x² + b y² + c z² + 2f yz + 2g xz + 2h xy + 2p x + 2q y + 2r z + d
    return (design_vector(x, y, z).T * coefficient_vector(coefficients))[0, 0]


def quadric_matrix(coefficients=None) -> sp.Matrix:
    """The 4x4 symmetric ``Q`` with ``F = [x, y, z, 1] Q [x, y, z, 1]^T`` (eq. (2))."""
    a, b, c, f, g, h, p, q, r, d = coefficient_vector(coefficients)
    return sp.Matrix([[a, h, g, p], [h, b, f, q], [g, f, c, r], [p, q, r, d]])


def constraint_matrix(k=4) -> sp.Matrix:
    """The 10x10 constraint matrix ``C`` of eq. (6) with the block ``C1`` of eq. (7).

    ``k`` may be a number or a symbol; the paper prints ``k = 4``, where the 3x3 block has
    ``-1`` on the diagonal and ``1`` off it and the ``f, g, h`` block is ``-4 I``. A number
    must be real and above 3, as for :func:`wristlib.fit.constraint_matrix`: for ``k ≤ 3``
    ``C1`` no longer has exactly one positive eigenvalue (it has ``k - 3``, see the chapter).
    """
    try:
        k = sp.sympify(k, strict=True)
        bad = k.is_number and not (k.is_real and k > 3)
    except sp.SympifyError:
        bad = True
    if bad:
        raise WristlibError(f"k must be a real number > 3, as in wristlib.fit.constraint_matrix, "
                            f"or a SymPy symbol to study every k; got {k!r}.")
    C = sp.zeros(10, 10)
    C[:3, :3] = (k / 2 - 1) * sp.ones(3, 3) - k / 2 * sp.eye(3)  # -1 on the diagonal
    C[3:6, 3:6] = -k * sp.eye(3)
    return C


def invariants(coefficients=None) -> tuple[sp.Expr, sp.Expr]:
    """``I = a + b + c`` and ``J = ab + bc + ca - f^2 - g^2 - h^2`` (Li and Griffiths)."""
    a, b, c, f, g, h = list(coefficient_vector(coefficients))[:6]
    return a + b + c, a * b + b * c + c * a - f**2 - g**2 - h**2


def ellipsoid_constraint(k=4, coefficients=None) -> sp.Expr:
    """``kJ - I^2``: positive for ``k = 4`` only on ellipsoids (Li and Griffiths' theorem)."""
    I, J = invariants(coefficients)
    return sp.sympify(k) * J - I**2


def constraint_in_eigenvalues(k=4, eigenvalues=None) -> sp.Expr:
    """``kJ - I^2`` of a quadric whose quadratic part has eigenvalues ``l1, l2, l3``.

    ``I`` and ``J`` are the trace and the sum of principal 2x2 minors, so in the principal
    frame they are ``l1 + l2 + l3`` and ``l1 l2 + l2 l3 + l3 l1``.
    """
    l1, l2, l3 = _three(eigenvalues if eigenvalues is not None
                        else sp.symbols("lambda1:4", positive=True), "eigenvalues")
    return ellipsoid_constraint(k, [l1, l2, l3] + [0] * 7)  # the quadric in its principal frame


def constraint_in_radii(radii=None) -> sp.Expr:
    """``4J - I^2`` of the ellipsoid ``sum (x_i / r_i)^2 = 1`` as a product of four factors.

    With ``s_i = 1 / r_i`` (so the eigenvalues are ``s_i^2``) it is Heron's product
    ``(s1 + s2 + s3)(-s1 + s2 + s3)(s1 - s2 + s3)(s1 + s2 - s3)``: positive exactly when the
    inverse radii satisfy the strict triangle inequalities, i.e. when
    ``1/r_min < 1/r_max + 1/r_mid``.
    """
    r1, r2, r3 = _three(radii if radii is not None else sp.symbols("r1:4", positive=True),
                        "radii")
    s1, s2, s3 = 1 / r1, 1 / r2, 1 / r3
    return (s1 + s2 + s3) * (-s1 + s2 + s3) * (s1 - s2 + s3) * (s1 + s2 - s3)


def conic_coefficient_vector(coefficients=None) -> sp.Matrix:
    """``[a, b, c, d, e, f]^T`` of ``a x^2 + b xy + c y^2 + d x + e y + f``, 6x1."""
    return _coefficients(coefficients, 6, CONIC_SYMBOLS)


def conic_design_vector(x, y) -> sp.Matrix:
    """``[x^2, xy, y^2, x, y, 1]^T``: the 2D design vector (Fitzgibbon's order)."""
    return sp.Matrix([x**2, x * y, y**2, x, y, 1])


def conic(x, y, coefficients=None) -> sp.Expr:
    """The conic ``a x^2 + b xy + c y^2 + d x + e y + f``."""
    return (conic_design_vector(x, y).T * conic_coefficient_vector(coefficients))[0, 0]


def ellipse_constraint_matrix() -> sp.Matrix:
    """Fitzgibbon's 6x6 ``C`` with ``a^T C a = 4ac - b^2``."""
    C = sp.zeros(6, 6)
    C[0, 2] = C[2, 0] = 2
    C[1, 1] = -1
    return C

