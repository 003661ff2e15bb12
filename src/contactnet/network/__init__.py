"""Frictional contact networks: adjacency, Molloy–Reed metrics, clusters, percolation (SPEC.md section 3)."""

from .wrapping import cluster_wrapping

__all__ = ["cluster_wrapping"]
