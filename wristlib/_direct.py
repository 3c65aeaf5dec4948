"""The direct, eigenvector solution shared by Fitzgibbon's ellipse fit and Li–Griffiths'.

Both minimise ``||D a||^2`` subject to ``a^T C a = 1`` where ``C`` is zero outside the block
of the quadratic coefficients (eqs. (5)–(6) of the paper). Splitting ``a = (u, v)`` into the
quadratic part ``u`` and the rest ``v``, the optimal ``v`` for a given ``u`` is a linear least
squares solution, ``v = -S22^-1 S21 u``, and what is left is the small generalised eigenproblem

    (S11 - S12 S22^-1 S21) u = lambda C1 u,

whose eigenvalue ``lambda = ||D a||^2`` is the objective (Halir and Flusser's reduction). The
points are centred and scaled first, so that the scatter matrix ``S = D^T D`` carries the
digits the fit needs; nearly degenerate points are decided by a QR of ``D`` instead.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from ._shapes import FitError, _eigh

# Relative size of the second-smallest singular value of the reduced design below which the
# points lie on more than one quadric (a space curve, e.g. a pure flexion arc), so that the
# fitted surface is not determined by them.
CURVE_TOLERANCE = 1e-10


# Relative singular value above which a Gram matrix decides alone: it carries singular values
# to about 1e-8 of the largest (the same floor as the flatness test of the points).
_GRAM_FLOOR = 1e-6
# Condition number of the linear columns' Gram matrix ``S22`` up to which it is inverted
# (on a joint's cap it is about 1e2; nearly flat points go to the QR).
_LINEAR_COND = 1e8
# Second-smallest over largest eigenvalue of the Schur complement below which its squaring costs
# digits that matter: noise-free caps of 3 to 10 degrees came out 5 to 30 times less accurate
# than by the QR (3e-8 against 1e-6 m on 3 degrees); noisy caps and real hand paths sit at
# 1e-3 to 4e-2, a curve shared by several quadrics at 1e-12 and below.
_SCHUR_FLOOR = 1e-4

# Rows of the blocks of tall_r_factor: below the size at which OpenBLAS runs LAPACK's QR on
# several threads.
_QR_BLOCK = 128


def tall_r_factor(a: np.ndarray) -> np.ndarray:
    """The triangular factor ``R`` of a QR factorisation of a tall matrix, block by block.

    OpenBLAS runs the QR of a matrix of more than a few hundred rows on several threads; on a
    busy machine those threads wait for each other, and one QR of 3600 x 10 took 0.15 s
    instead of 0.3 ms. So the rows are factored in blocks of ``_QR_BLOCK`` (one stacked call,
    each block single-threaded) and the stacked ``R`` factors again, until few rows remain:
    the tall-skinny QR (TSQR), backward stable like one Householder QR. Rows of ``R`` may
    differ in sign from LAPACK's, which nothing here depends on.

    Parameters
    ----------
    a : ndarray, shape (n, m)

    Returns
    -------
    ndarray, shape (min(n, m), m)
    """
    m = a.shape[1]
    while len(a) > 2 * _QR_BLOCK:
        k = len(a) // _QR_BLOCK
        r = np.linalg.qr(a[:k * _QR_BLOCK].reshape(k, _QR_BLOCK, m), mode="r")
        a = np.concatenate([r.reshape(k * m, m), a[k * _QR_BLOCK:]])
    return np.linalg.qr(a, mode="r")


def reduce_linear_block(design: np.ndarray, scatter: np.ndarray, n_quadratic: int,
                        what: str) -> tuple[np.ndarray, np.ndarray]:
    """Eliminate the linear coefficients: the Schur complement and ``T`` with ``v = -T u``.

    From the scatter matrix ``S = D^T D`` of the centred and scaled points (one product, the
    least any algebraic fit does): ``T = S22^-1 S21`` from the eigen-decomposition of the
    small ``S22``, and the Schur complement ``S11 - S12 T``. Squaring ``D`` loses digits
    only in proportion to ``||S11|| / ||S11 - S12 T||``, which the centring and scaling keep
    small: on noisy caps of 30 to 70 degrees and on real captures the fitted ellipsoid agrees
    with a QR of ``D`` to far below what the noise moves it (``tests/test_fit.py``). Where
    ``S22`` is ill conditioned (nearly flat points), or the Schur complement's two smallest
    eigenvalues are nearly zero against its largest (narrow, nearly noise-free caps, or points
    on a curve), a Householder QR of ``D`` decides, as exactly as floating point allows
    (:func:`_reduce_by_qr`).

    Parameters
    ----------
    design : ndarray, shape (n, m)
        Best in Fortran order (contiguous columns), as the fits lay it out.
    scatter : ndarray, shape (m, m)
        ``D^T D``.
    n_quadratic : int
    what : str

    Returns
    -------
    schur : ndarray, shape (n_quadratic, n_quadratic)
        ``S11 - S12 S22^-1 S21`` of the scatter matrix ``S = D^T D``, symmetric PSD.
    t : ndarray, shape (m - n_quadratic, n_quadratic)
        ``S22^-1 S21``.
    """
    s12, s22 = scatter[:n_quadratic, n_quadratic:], scatter[n_quadratic:, n_quadratic:]
    values, vectors = _eigh(s22)
    if values[0] * _LINEAR_COND > values[-1]:
        t = vectors @ ((vectors.T @ s12.T) / values[:, None])
        schur = scatter[:n_quadratic, :n_quadratic] - s12 @ t
        schur = (schur + schur.T) / 2
        spread = _eigh(schur, vectors=False)
        if spread[1] > _SCHUR_FLOOR * spread[-1]:
            return schur, t
    return _reduce_by_qr(design, n_quadratic, what)


def _reduce_by_qr(design: np.ndarray, n_quadratic: int, what: str):
    """:func:`reduce_linear_block` from one Householder QR of ``D``, for nearly degenerate points.

    With the columns reordered (linear, quadratic), ``R = [[R11, R12], [0, R22]]``: ``R22`` is
    the triangular factor of what the linear columns cannot explain, so
    ``S11 - S12 S22^-1 S21 = R22^T R22`` and ``S22^-1 S21 = R11^-1 R12``, without ``S^-1``,
    and the singular values of ``R22`` say to rounding whether the points lie on a curve.
    """
    n_linear = design.shape[1] - n_quadratic
    r = tall_r_factor(design[:, np.roll(np.arange(design.shape[1]), -n_quadratic)])
    r11, r12, r22 = r[:n_linear, :n_linear], r[:n_linear, n_linear:], r[n_linear:, n_linear:]
    diag = np.abs(np.diag(r11))
    if diag.min() <= 1e-12 * diag.max():
        raise FitError(f"the linear part of the {what} design matrix is singular: the points "
                       "do not span the space (all on a line or a plane?)")
    singular = np.linalg.svd(r22, compute_uv=False)
    # With fewer rows than columns (9 points for 10 coefficients) R22 is short and wide; its
    # missing singular values are zeros.
    singular = np.concatenate([singular, np.zeros(n_quadratic - len(singular))])
    if singular[-2] <= CURVE_TOLERANCE * singular[0]:
        raise FitError(f"the points lie on a curve shared by several quadrics (for instance a "
                       f"single arc of motion), so no unique {what} passes through them; "
                       f"record motion that sweeps a surface")
    schur = r22.T @ r22
    return (schur + schur.T) / 2, np.linalg.solve(r11, r12)


def eigensystem(schur: np.ndarray, constraint: np.ndarray, what: str):
    """Eigenvectors of ``C1^-1 schur`` with their eigenvalues and ``u^T C1 u``, and the one
    to use.

    The admissible eigenvector has ``u^T C1 u > 0`` and, among any such, the smallest
    eigenvalue ``||D a||^2 / (a^T C a)``, which minimises eq. (5). On exact data the wanted
    eigenvalue is 0 up to rounding and may come out of ``eig`` with either sign, so the sign of
    the eigenvalue is not a safe test; the sign of the constraint is.

    Returns
    -------
    eigenvalues : ndarray, shape (k,)
        Real parts of the eigenvalues, in the order of LAPACK's dgeev (as numpy's eig). Each is
        ``u^T S u / u^T C1 u`` of its vector, the objective of eq. (5) per unit constraint.
    vectors : ndarray, shape (k, k)
        Unit eigenvectors (columns), real parts.
    constraint_values : ndarray, shape (k,)
        ``u^T C1 u`` of each column.
    chosen : int
        The column of the admissible eigenvector.

    Raises
    ------
    FitError
        No eigenvector satisfies the constraint.
    """
    # LAPACK's dgeev directly: numpy's eig wrapper costs twice the 6 x 6 solve.
    eigenvalues, imaginary, _, vectors, info = lapack.dgeev(
        lapack.dgesv(constraint, schur)[2], compute_vl=0)
    if info:
        raise np.linalg.LinAlgError(f"the eigensolver did not converge ({info})")
    if imaginary.any():  # a complex pair: both columns take its real part, as numpy's would
        pairs = np.flatnonzero(imaginary > 0)
        vectors[:, pairs + 1] = vectors[:, pairs]
        vectors /= np.linalg.norm(vectors, axis=0)
    constraint_values = np.sum(vectors * (constraint @ vectors), axis=0)
    values = eigenvalues.tolist()
    candidates = [j for j, c in enumerate(constraint_values.tolist()) if c > 1e-12]
    if not candidates:
        raise FitError(f"no eigenvector satisfies the {what} constraint: the points are "
                       "degenerate for this fit")
    return eigenvalues, vectors, constraint_values, min(candidates, key=values.__getitem__)


def constrained_fit(design: np.ndarray, scatter: np.ndarray, n_quadratic: int,
                    constraint: np.ndarray, what: str) -> np.ndarray:
    """Minimise ``||D a||^2`` subject to ``a^T C a = 1`` with ``C`` nonzero in one block.

    Parameters
    ----------
    design : ndarray, shape (n, m)
        Rows are the design vectors of the points (eq. (3) for a quadric).
    scatter : ndarray, shape (m, m)
        ``D^T D``.
    n_quadratic : int
        Number of leading (quadratic) coefficients; ``C`` is ``constraint`` there, 0 elsewhere.
    constraint : ndarray, shape (n_quadratic, n_quadratic)
        The symmetric, invertible block ``C1`` (eq. (7) for the ellipsoid).
    what : str
        Name of the shape, for the messages.

    Returns
    -------
    ndarray, shape (m,)
        The minimiser ``a``, scaled so that ``a^T C a = 1``.
    """
    schur, t = reduce_linear_block(design, scatter, n_quadratic, what)
    eigenvalues, vectors, constraint_values, best = eigensystem(schur, constraint, what)
    u = vectors[:, best] / np.sqrt(constraint_values[best])
    return np.concatenate([u, -t @ u])
