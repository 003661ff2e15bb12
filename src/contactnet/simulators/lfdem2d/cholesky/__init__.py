"""Sparse Cholesky factorisation of 3x3-block matrices on particle graphs
(the 2D engine's resistance matrix): nested-dissection ordering,
supernodal multifrontal factorisation, multiple right-hand sides."""

from .factor import ORDERINGS, BlockCholesky, metis_order

__all__ = ["BlockCholesky", "ORDERINGS", "metis_order"]
