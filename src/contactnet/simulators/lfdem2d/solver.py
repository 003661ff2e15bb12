"""Sparse solve of the overdamped force and torque balance."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from contactnet.errors import SimulationError

from . import _kernels

__all__ = ["ResistanceSolver"]


class ResistanceSolver:
    """Factorise the (3N x 3N) SPD resistance matrix once per step and solve
    for several right-hand sides.

    The matrix is Stokes drag and rotational drag on the diagonal plus the
    6x6 pair blocks; it is assembled directly in compressed form by a numba
    kernel (sorted columns, so CSR of the symmetric matrix is also its CSC).

    Notes
    -----
    Solver choice: SuperLU (``scipy.sparse.linalg.splu``) with the
    minimum-degree ordering of ``A^T + A`` and ``SymmetricMode`` (diagonal
    pivots, the matrix is SPD) keeps the fill of a 2D contact graph near
    O(N log N).  Conjugate gradients are a poor match here: lubrication at
    near contact makes the condition number ~ 1/delta times the squared
    size of the clusters of near-touching particles, so CG (even with a
    block-Jacobi preconditioner) needs hundreds of iterations in the dense
    frictional regime, and even preconditioned with the exact factorisation
    of an earlier step it needs 6-19 iterations (no faster than
    refactorising, measured at N = 5000).  The direct factorisation costs
    ~10-15 ms at N = 1000 and solves the 3 right-hand sides (affine, contact,
    repulsive) for the price of one; its cost grows as ~N^1.4 (2D fill).
    """

    def __init__(self, n: int):
        self.n = int(n)
        self._lu = None
        self.matrix = None

    def factorize(self, i, j, blocks, radii):
        """Assemble and factorise; keeps the matrix for residual checks."""
        data, indices, indptr = _kernels.assemble_csr(self.n, i, j, blocks, radii)
        size = 3 * self.n
        a = sp.csc_matrix((data, indices, indptr), shape=(size, size))
        self.matrix = a
        try:
            self._lu = spla.splu(a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                 options=dict(SymmetricMode=True))
        except RuntimeError as exc:  # pragma: no cover - singular matrix cannot happen with Stokes drag
            raise SimulationError(f"the resistance matrix could not be factorised: {exc}") from exc

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Solve ``A x = rhs`` for rhs of shape (3N,) or (3N, k)."""
        return self._lu.solve(rhs)
