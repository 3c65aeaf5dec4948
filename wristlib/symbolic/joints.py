"""SymPy twins of :mod:`wristlib.joints`: the joints of eqs. (13)–(23) as symbolic matrices.

Each function returns a ``sympy.Matrix`` built from the symbols (or numbers) it is given, with
the conventions of the numeric module: the planar joints turn about z with the child's
direction on its x axis; the spatial joints use ``q = (θ, φ)`` with
``u = (sin θ cos φ, sin θ sin φ, cos θ)`` and the child's direction on its z axis. Functions
ending in ``_as_printed`` are the paper's formulas exactly as printed, kept so that the book can
show where they fail; the others are the forms the book uses.
"""

from __future__ import annotations

import sympy as sp

from .. import _checks
from . import lie as slie
from ._args import WristlibError, symbols
from .jacobian import joint_jacobian  # eq. (29), re-exported beside the joints it differentiates

__all__ = [
    "rotation_about", "hinge", "hinge_as_printed", "circle_translation", "circle",
    "circle_as_printed",
    "scale_matrix", "scale_matrix_as_printed", "ellipse_translation",
    "ellipse_translation_as_printed",
    "scaled_point_angle", "scaled_point_angle_as_printed", "ellipse_normal",
    "ellipse_normal_angle", "ellipse",
    "polar_direction", "sphere_rotation", "sphere_rotation_as_printed", "sphere",
    "ellipsoid_rotation_as_printed", "ellipsoid_normal", "ellipsoid", "simbody_ellipsoid",
    "joint_jacobian",
]

_E = sp.eye(3)


def rotation_about(axis: int, angle) -> sp.Matrix:
    """``e^{ê_axis angle}`` by Rodrigues' formula (eq. 12); ``axis`` 0, 1, 2 for x, y, z.

    For a unit axis ``e`` eq. (12) is ``cos(angle) I + (1 - cos(angle)) e eᵀ + sin(angle) ê``
    (with ``ê² = e eᵀ - I``): built in that form, the entries come out as ``cos``, ``±sin``, 0
    and 1 without a simplification (which, for an angle such as eq. (17)'s ``atan2``, took a
    large part of the chapters' time).
    """
    # A Python index would take -1 as z silently and 3 as an IndexError.
    if not _checks.is_count(axis) or axis not in (0, 1, 2):
        raise WristlibError(f"axis must be 0, 1 or 2 (x, y or z); got {axis!r}.")
    e = _E[:, int(axis)]
    c = sp.cos(angle)
    return c * sp.eye(3) + (1 - c) * e * e.T + sp.sin(angle) * slie.hat(e)


def hinge(q) -> sp.Matrix:
    """The hinge of eq. (13) with its joint variable: ``[[e^{ω̂ q}, 0], [0, 1]]``, ω = e_z."""
    return slie.se3(rotation_about(2, q), sp.zeros(3, 1))


def hinge_as_printed() -> sp.Matrix:
    """Eq. (13) as printed, ``e^{ω̂}`` with ω = e_z: a constant turn by 1 rad, no variable."""
    return slie.se3(slie.exp_so3(_E[:, 2]), sp.zeros(3, 1))


def circle_translation(q, r) -> sp.Matrix:
    """``p^circle = (r cos q, r sin q, 0)`` of eq. (14)."""
    return sp.Matrix([r * sp.cos(q), r * sp.sin(q), 0])


def circle(q, r) -> sp.Matrix:
    """The circle joint of eq. (14) with its joint variable in the exponent."""
    return slie.se3(rotation_about(2, q), circle_translation(q, r))


def circle_as_printed(q, r) -> sp.Matrix:
    """Eq. (14) as printed: the rotation ``e^{ω̂}`` lacks q, only the translation moves."""
    return slie.se3(slie.exp_so3(_E[:, 2]), circle_translation(q, r))


def scale_matrix(a, b, c=1) -> sp.Matrix:
    """``M = diag(a, b, c)``; for the planar joints ``c = 1`` keeps it invertible (eq. 15*)."""
    return sp.diag(a, b, c)


def scale_matrix_as_printed(a, b) -> sp.Matrix:
    """``M`` of eqs. (15) and (18) as printed, ``diag(a, b, 0)``: singular, no ``M⁻¹``."""
    return sp.diag(a, b, 0)


def ellipse_translation(q, a, b) -> sp.Matrix:
    """Eq. (15): ``M p^circle`` with eq. (14)'s ``p^circle``, r = 1: ``(a cos q, b sin q, 0)``."""
    return scale_matrix(a, b) * circle_translation(q, 1)


def ellipse_translation_as_printed(q, a, b, r=1) -> sp.Matrix:
    """Eq. (18)'s translation as printed, ``M (r sin q, r cos q, 0)``: sine and cosine swapped."""
    return scale_matrix_as_printed(a, b) * sp.Matrix([r * sp.sin(q), r * sp.cos(q), 0])


def scaled_point_angle(theta, a, b):
    """Eq. (17) with ``atan2``: the polar angle of the scaled point ``(a cos θ, b sin θ)``."""
    return sp.atan2(b * sp.sin(theta), a * sp.cos(theta))


def scaled_point_angle_as_printed(theta, a, b):
    """Eq. (17) as printed: ``atan(b sin θ / (a cos θ))``."""
    return sp.atan(b * sp.sin(theta) / (a * sp.cos(theta)))


def ellipse_normal(theta, a, b) -> sp.Matrix:
    """Eq. (16) with the invertible 2x2 block: ``(M⁻¹)ᵀ n^circle = (cos θ / a, sin θ / b)``.

    Not of unit length when ``a ≠ b`` (the paper's own remark under eq. 16), so it must be
    normalised after the map, not before.
    """
    M2 = sp.diag(a, b)
    return M2.inv().T * sp.Matrix([sp.cos(theta), sp.sin(theta)])


def ellipse_normal_angle(theta, a, b):
    """The angle of the normal at ``(a cos θ, b sin θ)``: ``atan2(a sin θ, b cos θ)``."""
    return sp.atan2(a * sp.sin(theta), b * sp.cos(theta))


def ellipse(q, a, b, orientation: str = "normal") -> sp.Matrix:
    """The ellipse joint of eqs. (15)–(18): ``[[Rz(ψ), (a cos q, b sin q, 0)], [0, 1]]``.

    ``orientation`` chooses ψ as :class:`wristlib.joints.EllipseJoint` does: ``"as_printed"``
    (eq. 17 with atan), ``"radial"`` (atan2), ``"normal"`` (the normal's angle).
    """
    angle = {"as_printed": scaled_point_angle_as_printed, "radial": scaled_point_angle,
             "normal": ellipse_normal_angle}
    _checks.choice(orientation, "orientation", angle)
    return slie.se3(rotation_about(2, angle[orientation](q, a, b)), ellipse_translation(q, a, b))


def polar_direction(theta, phi) -> sp.Matrix:
    """``u = (sin θ cos φ, sin θ sin φ, cos θ)``, the direction of eq. (22)'s ``p^sphere``."""
    return sp.Matrix([sp.sin(theta) * sp.cos(phi), sp.sin(theta) * sp.sin(phi), sp.cos(theta)])


def sphere_rotation_as_printed(theta, phi) -> sp.Matrix:
    """Eq. (20): ``e^{ω̂1 θ} e^{ω̂2 φ}`` with ω1 = e_x, ω2 = e_z, i.e. ``Rx(θ) Rz(φ)``."""
    return rotation_about(0, theta) * rotation_about(2, phi)


def sphere_rotation(theta, phi) -> sp.Matrix:
    """The rotation of eq. (22*), ``Rz(φ) Ry(θ)``, whose z column is ``u(θ, φ)``."""
    return rotation_about(2, phi) * rotation_about(1, theta)


def sphere(theta, phi, r, orientation: str = "radial") -> sp.Matrix:
    """The sphere joints of eqs. (21)–(22) (``r = 0`` is eq. 21); rotation by ``orientation``.

    ``"radial"``: the book's ``Rz(φ) Ry(θ)``; ``"as_printed"``: eq. (20) as printed.
    """
    _checks.choice(orientation, "orientation", ("radial", "as_printed"))
    R = (sphere_rotation if orientation == "radial" else sphere_rotation_as_printed)(theta, phi)
    return slie.se3(R, r * polar_direction(theta, phi))


def ellipsoid_rotation_as_printed(theta, phi, a, b) -> sp.Matrix:
    """Eq. (23)'s rotation as printed: ``Rx(atan(b sin θ/a cos θ)) Rz(atan(b sin φ/a cos φ))``."""
    return (rotation_about(0, scaled_point_angle_as_printed(theta, a, b))
            * rotation_about(2, scaled_point_angle_as_printed(phi, a, b)))


def ellipsoid_normal(theta, phi, radii) -> sp.Matrix:
    """The (unnormalised) outward normal ``M⁻¹ u`` of the ellipsoid at ``p = M u``."""
    return sp.diag(*_radii(radii)).inv() * polar_direction(theta, phi)


def _radii(radii) -> list:
    """Three semi-axes as SymPy objects (NumPy scalars carry a ``shape`` SymPy would misread).

    Symbols are taken as given; a number must be a positive length, as in the numeric joint
    (a zero radius has no M⁻¹, a negative one mirrors the surface).
    """
    values = []
    if not isinstance(radii, str | bytes):  # iterated per character, "abc" became a, b, c
        try:
            values = [sp.sympify(float(x) if hasattr(x, "dtype") else x) for x in radii]
        except (TypeError, ValueError, sp.SympifyError):
            pass
    if len(values) != 3 or any(v.is_number and v.is_positive is not True for v in values):
        raise WristlibError(f"radii must be three positive semi-axes, numbers or symbols (e.g. "
                            f"sp.symbols('a b c'), not a string), as in wristlib.joints; got "
                            f"{radii!r}.")
    return values


def _frame_from_normal(n: sp.Matrix, t: sp.Matrix) -> sp.Matrix:
    e3 = n / sp.sqrt(n.dot(n))
    w = t - e3 * t.dot(e3)
    e1 = w / sp.sqrt(w.dot(w))
    return sp.Matrix.hstack(e1, e3.cross(e1), e3)


def ellipsoid(theta, phi, radii, orientation: str = "normal") -> sp.Matrix:
    """The ellipsoid joint, eq. (23), in one of the four conventions of the numeric module.

    ``"as_printed"``: eq. (23) as printed. ``"sphere"``: ``Rz(φ) Ry(θ)`` kept, translation scaled.
    ``"radial"`` / ``"normal"``: z axis along ``M u`` / ``M⁻¹ u``, x axis the meridian tangent
    ``∂p/∂θ`` made orthogonal to it (eq. 23*). The translation is ``M u`` in all four.
    """
    radii = _radii(radii)
    _checks.choice(orientation, "orientation", ("normal", "radial", "sphere", "as_printed"))
    M = sp.diag(*radii)
    u = polar_direction(theta, phi)
    p = M * u
    if orientation == "as_printed":
        R = ellipsoid_rotation_as_printed(theta, phi, radii[0], radii[1])
    elif orientation == "sphere":
        R = sphere_rotation(theta, phi)
    else:  # the frame needs ∂p/∂θ
        symbols(theta, "theta", f"a SymPy symbol for the {orientation!r} frame, which "
                "differentiates p by θ (substitute numbers afterwards with .subs(theta, value))",
                many=False)
        n = p if orientation == "radial" else M.inv() * u
        R = _frame_from_normal(n, p.diff(theta))
    return slie.se3(R, p)


def simbody_ellipsoid(q1, q2, q3, radii) -> sp.Matrix:
    """Simbody's / OpenSim's / Pinocchio's ellipsoid joint: ``R = Rx Ry Rz``, ``p = M R e_z``."""
    R = rotation_about(0, q1) * rotation_about(1, q2) * rotation_about(2, q3)
    return slie.se3(R, sp.diag(*_radii(radii)) * R[:, 2])

