"""SymPy forms of the joint Jacobian and the twist recursion, eqs. (24)–(29).

The twin of :mod:`wristlib.chain` and of ``Joint.S``: the chapters derive with these and check
the numeric library against them. Every function takes SymPy matrices built from symbols (for
instance a joint of :mod:`wristlib.symbolic.joints`) and returns ``sympy.Matrix`` objects;
twists are ordered (ω, v) as in eq. (24).
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from .. import _checks
from ._args import pose, symbols
from .lie import inv_se3, twist_hat, twist_vee

__all__ = [
    "simplify_matrix", "body_twist", "joint_jacobian", "joint_jacobian_columns",
    "position_jacobian", "transport", "chain_twist_residual", "lambdify_jacobian",
]


_TIME = "the SymPy symbol of time the poses depend on"
_VARIABLES = "a SymPy symbol or a sequence of symbols (the joint variables)"


def simplify_matrix(M, *, method: str = "trigsimp") -> sp.Matrix:
    """Simplify every entry of ``M``: ``"trigsimp"`` (fast, default), ``"simplify"`` or ``"none"``.

    ``"trigsimp"`` uses sin² + cos² = 1 alone, exactly: a polynomial in sines and cosines is
    reduced by it, a quotient or a root cancelled with it; an angle that is a number goes to
    ``sympy.trigsimp``.

    Parameters
    ----------
    M : sympy.Matrix
    method : {"trigsimp", "simplify", "none"}

    Returns
    -------
    sympy.Matrix
    """
    M = sp.Matrix(M)
    _checks.choice(method, "method", ("trigsimp", "simplify", "none"))
    if method == "none":
        return M
    if method == "trigsimp":
        return M.applyfunc(lambda e: _trigsimp(e) if e.has(sp.Symbol) else e)
    return M.applyfunc(sp.simplify)


def _trigsimp(e: sp.Expr) -> sp.Expr:
    # SymPy's trigsimp searches many rewritings; the entries of a pose, its derivatives and
    # twists need only sin² + cos² = 1, applied exactly by _pythagoras some ten to twenty times
    # faster, to trigsimp's form or a shorter one. A numeric angle (a printed joint's 1 rad)
    # keeps trigsimp, for its cos(q - 1).
    quotient = any(p.exp.is_negative or not p.exp.is_integer for p in e.atoms(sp.Pow))
    if any(f.args[0].is_number for f in e.atoms(sp.sin, sp.cos)):
        return sp.trigsimp(sp.cancel(e) if quotient else sp.expand(e))
    if not quotient:
        return _pythagoras(e)
    # a quotient or a root: cancelled with every sin² lowered to 1 - cos² (so that equal
    # factors look equal), then each sum in its shortest form
    e = sp.cancel(e)
    for u in sorted({f.args[0] for f in e.atoms(sp.sin)}, key=sp.default_sort_key):
        e = sp.cancel(e.replace(*_lower(sp.sin(u), sp.cos(u))))
    return e.replace(lambda x: x.is_Add and x.has(sp.sin, sp.cos), _pythagoras)


def _pythagoras(e: sp.Expr) -> sp.Expr:
    """A polynomial in sines and cosines, reduced by sin² + cos² = 1 angle by angle.

    Zero if it is zero (every sin² lowered to 1 - cos² is the canonical remainder); otherwise,
    per angle, the shortest form of :func:`_shortest`, the terms also taken in groups that share
    their other factors (``b cos²θ - b cos²φ cos²θ`` becomes ``b sin²φ cos²θ``).
    """
    e = sp.expand(e)
    angles = sorted({f.args[0] for f in e.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
    canonical = e
    for u in angles:
        canonical = sp.expand(canonical.replace(*_lower(sp.sin(u), sp.cos(u))))
    if canonical == 0:
        return canonical
    e = _passes(e, angles)
    # A pass over one angle can free a sum in another that was passed already (cos²φ +
    # sin²φ cos²θ + sin²φ sin²θ becomes cos²φ + sin²φ only at θ): the passes repeat while
    # they shorten it, and the canonical remainder competes too.
    while sp.count_ops(shorter := _passes(e, angles)) < sp.count_ops(e):
        e = shorter
    return sp.factor_terms(min([e, canonical], key=sp.count_ops))


def _passes(e: sp.Expr, angles) -> sp.Expr:
    for u in angles:
        e = _shortest_by_groups(e, sp.sin(u), sp.cos(u))
    return e


def _shortest_by_groups(e: sp.Expr, s: sp.Expr, c: sp.Expr) -> sp.Expr:
    # the shorter of e's shortest form in (s, c) and the sum of its groups' shortest forms
    groups = {}
    for term in sp.Add.make_args(e):
        rest, trig = term.as_independent(s, c, as_Add=False)
        groups[rest] = groups.get(rest, 0) + trig
    grouped = sp.expand(sp.Add(*[rest * _shortest(p, s, c) for rest, p in groups.items()]))
    return min([_shortest(e, s, c), grouped], key=sp.count_ops)


def _shortest(e: sp.Expr, s: sp.Expr, c: sp.Expr) -> sp.Expr:
    # the shortest of three exact forms: every s² lowered to 1 - c², every c² to 1 - s², or
    # every term raised to one degree in (s, c) with factors s² + c²
    lowered = [sp.expand(e.replace(*_lower(f, g))) for f, g in ((s, c), (c, s))]
    return min([*lowered, _homogeneous(lowered[0], s, c)], key=sp.count_ops)


def _lower(f: sp.Expr, g: sp.Expr):
    # the rule f**k -> f**(k % 2) (1 - g**2)**(k // 2), for Expr.replace
    return (lambda x: x.is_Pow and x.base == f and x.exp.is_Integer and x.exp >= 2,
            lambda x: f ** (x.exp % 2) * (1 - g**2) ** (x.exp // 2))


def _homogeneous(e: sp.Expr, s: sp.Expr, c: sp.Expr) -> sp.Expr:
    try:
        terms = sp.Poly(e, s, c).terms()
    except sp.PolynomialError:  # s or c inside another function: left as it is
        return e
    top = max(i + j for (i, j), _ in terms)
    if any((top - i - j) % 2 for (i, j), _ in terms):
        return e
    return sp.expand(sum(k * s**i * c**j * (s**2 + c**2) ** ((top - i - j) // 2)
                         for (i, j), k in terms))


def body_twist(T, t: sp.Symbol, *, simplify: str = "trigsimp") -> sp.Matrix:
    """Eq. (24): the body twist ``(T⁻¹ dT/dt)^∨`` of a pose that depends on time ``t``.

    The paper prints ``T⁻¹ T̂``; the derivative ``Ṫ`` is meant.

    Parameters
    ----------
    T : sympy.Matrix, shape (4, 4)
        A pose whose entries are functions of ``t``.
    t : sympy.Symbol
    simplify : str
        See :func:`simplify_matrix`.

    Returns
    -------
    sympy.Matrix, shape (6, 1)
    """
    T = pose(T, "T")
    t = symbols(t, "t", _TIME, many=False)[0]
    # The six entries of the twist are simplified, not the sixteen of T⁻¹ Ṫ: its diagonal and
    # last row are zero, its other entries pairwise opposite.
    return simplify_matrix(twist_vee(inv_se3(T) * T.diff(t)), method=simplify)


def joint_jacobian_columns(G, q, *, simplify: str = "trigsimp") -> list[sp.Matrix]:
    """The matrices ``G⁻¹ ∂G/∂q_k`` of eq. (27), one per joint variable (each in se(3))."""
    G = pose(G, "G")
    Ginv = inv_se3(G)
    qs = symbols(q, "q", _VARIABLES)
    # entry by entry: Matrix.diff's array-derivative machinery adds a tenth for a large G
    return [simplify_matrix(Ginv * G.applyfunc(lambda e, s=s: e.diff(s)), method=simplify)
            for s in qs]


def joint_jacobian(G, q, *, simplify: str = "trigsimp") -> sp.Matrix:
    """The joint Jacobian of eq. (29) as columns: ``S = [(G⁻¹ ∂G/∂q_1)^∨ … (G⁻¹ ∂G/∂q_n)^∨]``.

    The paper prints a transpose around the bracket, which would make ``S`` an n×6 matrix and
    ``u = S q̇`` (eq. 28) undefined; the columns are what eq. (28) needs.

    Parameters
    ----------
    G : sympy.Matrix, shape (4, 4)
        The joint's pose as a function of ``q``.
    q : sympy.Symbol or sequence of sympy.Symbol
        The joint variables.
    simplify : str
        See :func:`simplify_matrix`.

    Returns
    -------
    sympy.Matrix, shape (6, n)
        Twists (ω, v) in the child's frame.
    """
    columns = joint_jacobian_columns(G, q, simplify="none")
    # the twists' entries are simplified, not the columns', as in body_twist
    return simplify_matrix(sp.Matrix.hstack(*map(twist_vee, columns)), method=simplify)


def position_jacobian(G, q, *, simplify: str = "trigsimp") -> sp.Matrix:
    """``∂p/∂q = R v_k`` from the linear rows of eq. (29), shape (3, n).

    Equal to differentiating the translation of ``G`` directly; the chapter shows both.
    """
    G = pose(G, "G")
    S = joint_jacobian(G, q, simplify=simplify)
    return simplify_matrix(G[:3, :3] * S[3:, :], method=simplify)


def transport(G, xi) -> sp.Matrix:
    """The first term of eq. (25): ``(G⁻¹ ξ̂ G)^∨``, a twist carried into the child's frame."""
    G = pose(G, "G")
    return twist_vee(inv_se3(G) * twist_hat(xi) * G)


def chain_twist_residual(T_parent, G, t: sp.Symbol, *, simplify: str = "trigsimp") -> sp.Matrix:
    """Eq. (25) checked: ``T_i⁻¹ Ṫ_i − (G⁻¹ (T_{i-1}⁻¹ Ṫ_{i-1}) G + G⁻¹ Ġ)``.

    With ``T_i = T_{i-1} G`` (eq. 8) this is zero for any time-dependent poses: the product
    rule on eq. (8) gives eq. (25).

    Parameters
    ----------
    T_parent, G : sympy.Matrix, shape (4, 4)
        Poses depending on ``t``.
    t : sympy.Symbol

    Returns
    -------
    sympy.Matrix, shape (4, 4)
        The residual, simplified (the zero matrix when eq. (25) holds).
    """
    T = pose(T_parent, "T_parent")
    G = pose(G, "G")
    t = symbols(t, "t", _TIME, many=False)[0]
    Ti = T * G
    lhs = inv_se3(Ti) * Ti.diff(t)
    rhs = inv_se3(G) * (inv_se3(T) * T.diff(t)) * G + inv_se3(G) * G.diff(t)
    return simplify_matrix(sp.expand(lhs - rhs), method=simplify)


def lambdify_jacobian(G, q: Sequence[sp.Symbol] | sp.Symbol, params: Sequence = (), *,
                      simplify: str = "trigsimp", cse: bool = True):
    """A NumPy function ``f(*q, *params) -> (6, n)`` of the symbolic ``S(q)`` of eq. (29).

    For cross-checks and for the benchmark's per-configuration loop. ``cse`` shares common
    subexpressions in the generated code, which for the unsimplified forms is many times
    faster both to generate and to call.
    """
    # Anything but symbols here ends up in the generated function's signature: a number gave
    # a SyntaxError from inside lambdify.
    parameters = symbols(params, "params", "SymPy symbols (the parameters left in G, such as "
                         "radii; substitute numbers into G with G.subs instead)", minimum=0)
    S = joint_jacobian(G, q, simplify=simplify)
    arguments = [*symbols(q, "q", _VARIABLES), *parameters]
    if not cse:
        return sp.lambdify(arguments, S, modules="numpy")
    # lambdify is handed the shared form: given S itself, it walks S's whole tree twice more
    # (for its symbols and functions), which for an unsimplified S is most of its time
    shared = sp.cse(S, list=False)
    return sp.lambdify(arguments, shared[1], modules="numpy", cse=lambda _: shared)
