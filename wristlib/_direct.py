"""The direct, eigenvector solution shared by Fitzgibbon's ellipse fit and Li–Griffiths'.

Both minimise ``||D a||^2`` subject to ``a^T C a = 1`` where ``C`` is zero outside the block
of the quadratic coefficients (eqs. (5)–(6) of the paper). Splitting ``a = (u, v)`` into the
quadratic part ``u`` and the rest ``v``, the optimal ``v`` for a given ``u`` is a linear least
squares solution, ``v = -S22^-1 S21 u``, and what is left is the small generalised eigenproblem

    (S11 - S12 S22^-1 S21) u = lambda C1 u,

whose eigenvalue ``lambda = ||D a||^2`` is the objective (Halir and Flusser's reduction). The
Schur complement is formed from a QR factorisation of the design matrix (CholeskyQR2, or a
Householder QR where the points are nearly degenerate) rather than from ``S22^-1``: it is the
Gram matrix of what the linear terms cannot explain, so it stays positive semi-definite in
floating point, and no digits are lost to squaring ``D``.
"""

from __future__ import annotations

import numpy as np

from ._shapes import FitError

# Relative size of the second-smallest singular value of the reduced design below which the
# points lie on more than one quadric (a space curve, e.g. a pure flexion arc), so that the
# fitted surface is not determined by them.
CURVE_TOLERANCE = 1e-10


# Condition number of a matrix above which CholeskyQR2 is not trusted (it is accurate below
# about 1e8; a fit's design matrix on centred, scaled points is far below that unless the
# points are nearly degenerate, when the Householder QR decides).
_CHOLESKY_COND = 1e6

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


def cholesky_qr(a: np.ndarray, order: np.ndarray) -> np.ndarray | None:
    """``R`` of ``a[:, order] = Q R`` by CholeskyQR2, or None where it would not be accurate.

    ``a^T a = R1^T R1`` (one BLAS call and a Cholesky factor), ``Q1 = a R1^-1``, and once more
    on ``Q1``: the second pass restores the digits the Gram matrix squared away, so that ``R``
    is as accurate as a Householder QR's whenever the condition number of ``a`` is below about
    ``1e8`` (Fukaya, Nakatsukasa et al., *CholeskyQR2*, 2014); above :data:`_CHOLESKY_COND` it
    returns None and the caller takes :func:`tall_r_factor`. It costs two products with ``a``
    instead of a QR's many passes over it.
    """
    gram = (a.T @ a)[order][:, order]
    try:
        r1 = np.linalg.cholesky(gram).T
    except np.linalg.LinAlgError:
        return None
    singular = np.linalg.svd(r1, compute_uv=False)
    if not singular[-1] > singular[0] / _CHOLESKY_COND:
        return None
    back = np.empty_like(r1)
    back[order] = np.linalg.inv(r1)  # a[:, order] R1^-1 = a (P R1^-1)
    q = a @ back
    return np.linalg.cholesky(q.T @ q).T @ r1


def reduce_linear_block(design: np.ndarray, n_quadratic: int,
                        what: str) -> tuple[np.ndarray, np.ndarray]:
    """Eliminate the linear coefficients: the Schur complement and ``T`` with ``v = -T u``.

    Parameters
    ----------
    design : ndarray, shape (n, m)
    n_quadratic : int
    what : str

    Returns
    -------
    schur : ndarray, shape (n_quadratic, n_quadratic)
        ``S11 - S12 S22^-1 S21`` of the scatter matrix ``S = D^T D``, symmetric PSD.
    t : ndarray, shape (m - n_quadratic, n_quadratic)
        ``S22^-1 S21``.
    """
    m = design.shape[1]
    n_linear = m - n_quadratic
    # One QR of the columns reordered (linear, quadratic): R = [[R11, R12], [0, R22]]. Then
    # R22 is the triangular factor of what the linear columns cannot explain, so
    # S11 - S12 S22^-1 S21 = R22^T R22 and S22^-1 S21 = R11^-1 R12, without S^-1.
    order = np.roll(np.arange(m), -n_quadratic)
    r = cholesky_qr(design, order)
    if r is None:
        r = tall_r_factor(design[:, order])
    r11 = r[:n_linear, :n_linear]
    r12 = r[:n_linear, n_linear:]
    r22 = r[n_linear:, n_linear:]
    diag = np.abs(np.diag(r11))
    if diag.min() <= 1e-12 * diag.max():
        raise FitError(f"the linear part of the {what} design matrix is singular: the points "
                       "do not span the space (all on a line or a plane?)")
    t = np.linalg.solve(r11, r12)
    singular = np.linalg.svd(r22, compute_uv=False)
    # With fewer rows than columns (9 points for 10 coefficients) R22 is short and wide; its
    # missing singular values are zeros.
    singular = np.concatenate([singular, np.zeros(n_quadratic - len(singular))])
    if singular[-2] <= CURVE_TOLERANCE * singular[0]:
        raise FitError(f"the points lie on a curve shared by several quadrics (for instance a "
                       f"single arc of motion), so no unique {what} passes through them; "
                       f"record motion that sweeps a surface")
    schur = r22.T @ r22
    return (schur + schur.T) / 2, t


def eigensystem(schur: np.ndarray, constraint: np.ndarray):
    """Eigenvectors of ``C1^-1 schur`` with their eigenvalues, ``u^T C1 u`` and ``u^T S u``.

    Returns
    -------
    eigenvalues : ndarray, shape (k,)
        Real parts of the eigenvalues as ``numpy.linalg.eig`` returns them.
    vectors : ndarray, shape (k, k)
        Unit eigenvectors (columns), real parts.
    constraint_values : ndarray, shape (k,)
        ``u^T C1 u`` of each column.
    objectives : ndarray, shape (k,)
        ``u^T (S11 - S12 S22^-1 S21) u`` of each column.
    """
    eigenvalues, vectors = np.linalg.eig(np.linalg.solve(constraint, schur))
    vectors = np.real(vectors)
    vectors = vectors / np.linalg.norm(vectors, axis=0)
    constraint_values = np.einsum("ij,ik,kj->j", vectors, constraint, vectors)
    objectives = np.einsum("ij,ik,kj->j", vectors, schur, vectors)
    return np.real(eigenvalues), vectors, constraint_values, objectives


def choose(constraint_values: np.ndarray, objectives: np.ndarray, what: str) -> int:
    """Index of the admissible eigenvector: ``u^T C1 u > 0`` and the smallest objective.

    On exact data the wanted eigenvalue is 0 up to rounding and may come out of ``eig`` with
    either sign, so the sign of the eigenvalue is not a safe test; the sign of the constraint
    is, and among any candidates the smallest ``||D a||^2 / (a^T C a)`` minimises eq. (5).
    """
    candidates = np.flatnonzero(constraint_values > 1e-12)
    if candidates.size == 0:
        raise FitError(f"no eigenvector satisfies the {what} constraint: the points are "
                       "degenerate for this fit")
    ratios = objectives[candidates] / constraint_values[candidates]
    return int(candidates[np.argmin(ratios)])


def constrained_fit(design: np.ndarray, n_quadratic: int, constraint: np.ndarray,
                    what: str) -> tuple[np.ndarray, float]:
    """Minimise ``||D a||^2`` subject to ``a^T C a = 1`` with ``C`` nonzero in one block.

    Parameters
    ----------
    design : ndarray, shape (n, m)
        Rows are the design vectors of the points (eq. (3) for a quadric).
    n_quadratic : int
        Number of leading (quadratic) coefficients; ``C`` is ``constraint`` there, 0 elsewhere.
    constraint : ndarray, shape (n_quadratic, n_quadratic)
        The symmetric, invertible block ``C1`` (eq. (7) for the ellipsoid).
    what : str
        Name of the shape, for the messages.

    Returns
    -------
    a : ndarray, shape (m,)
        The minimiser, scaled so that ``a^T C a = 1``.
    objective : float
        ``||D a||^2`` at the minimiser (the eigenvalue ``lambda``), >= 0 up to rounding.
    """
    schur, t = reduce_linear_block(design, n_quadratic, what)
    _, vectors, constraint_values, objectives = eigensystem(schur, constraint)
    best = choose(constraint_values, objectives, what)
    u = vectors[:, best] / np.sqrt(constraint_values[best])
    a = np.concatenate([u, -t @ u])
    return a, float(max(objectives[best] / constraint_values[best], 0.0))
