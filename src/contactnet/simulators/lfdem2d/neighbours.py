"""Near-neighbour pairs under Lees–Edwards boundaries (cell list)."""

from __future__ import annotations

import numpy as np

from contactnet import _kernels as _core_kernels
from contactnet.box import Box
from contactnet.contacts import _cell_grid
from contactnet.errors import SimulationError

__all__ = ["NeighbourSearch"]


class NeighbourSearch:
    """Cell-list search of pairs with surface gap below ``max_gap``.

    Wraps the foundation kernel :func:`contactnet._kernels.neighbour_pairs`
    for a sheared periodic 2D box whose tilt changes every step; keeps the
    output capacity between calls.

    Parameters
    ----------
    lx, ly : float
        Box edge lengths.
    radii : numpy.ndarray, shape (N,)
    max_gap : float
        Absolute surface-gap cut-off.

    Notes
    -----
    O(N) per call for bounded polydispersity: the cells are at least one
    cut-off wide in real space under any tilt (the cell grid is recomputed
    from the plane spacings of the current tilted cell).
    """

    def __init__(self, lx: float, ly: float, radii: np.ndarray, max_gap: float):
        self.lx = float(lx)
        self.ly = float(ly)
        self.radii = np.ascontiguousarray(radii, dtype=np.float64)
        self.max_gap = float(max_gap)
        self.cutoff = 2.0 * float(self.radii.max()) + self.max_gap
        self.capacity = 8 * len(self.radii) + 64
        self.periodic = np.array([True, True])
        # the x plane spacing shrinks with |tilt| <= Lx/2 to Lx Ly / sqrt(Ly^2 + Lx^2/4)
        worst_x = self.lx * self.ly / np.hypot(self.ly, 0.5 * self.lx)
        if self.cutoff > 0.5 * min(worst_x, self.ly):
            raise SimulationError(
                f"the box ({self.lx:.3g} x {self.ly:.3g}) is too small for the interaction range {self.cutoff:.3g}: "
                "use more particles")

    def cell(self, tilt: float) -> np.ndarray:
        """Reduced (2, 2) cell matrix for the Lees–Edwards offset ``tilt``."""
        t = tilt - np.floor(tilt / self.lx + 0.5) * self.lx
        return np.array([[self.lx, t], [0.0, self.ly]])

    def pairs(self, positions: np.ndarray, tilt: float, sort: bool = True):
        """Pairs ``(i, j, branch)``, ``i < j`` (sorted by ``(i, j)`` when
        ``sort``; otherwise in the deterministic cell-list order),
        ``branch = minimum image r_j - r_i`` under the current tilt."""
        cell = self.cell(tilt)
        n_cells = _cell_grid(Box([self.lx, self.ly], tilt=cell[0, 1]), self.cutoff)
        frac = np.empty_like(positions)
        frac[:, 1] = positions[:, 1] / self.ly
        frac[:, 0] = (positions[:, 0] - cell[0, 1] * frac[:, 1]) / self.lx
        frac -= np.floor(frac)
        while True:
            i, j, b, count = _core_kernels.neighbour_pairs(positions, self.radii, frac, cell, self.periodic,
                                                           n_cells, self.max_gap, 0.0, self.capacity)
            if count <= self.capacity:
                break
            self.capacity = int(count * 1.2) + 16
        i = i[:count]
        j = j[:count]
        b = b[:count]
        if not sort:
            return i, j, b
        order = np.lexsort((j, i))
        return i[order], j[order], b[order]
