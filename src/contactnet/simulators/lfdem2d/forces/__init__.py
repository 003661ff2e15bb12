"""Pair interactions of the 2D LF-DEM engine: lubrication resistances,
Cundall–Strack contacts (critical-load model), double-layer repulsion.
Documented wrappers here; numba kernels in :mod:`._kernels`."""

from .contact import contact_forces
from .lubrication import RESISTANCE_NAMES, lubrication_resistances, pair_resistance_matrix
from .repulsion import electrostatic_repulsion

__all__ = ["lubrication_resistances", "pair_resistance_matrix", "RESISTANCE_NAMES", "contact_forces",
           "electrostatic_repulsion"]
