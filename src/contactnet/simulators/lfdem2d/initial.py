"""Bidisperse initial states without overlap (reproducible from a seed)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from contactnet.errors import SimulationError

from . import _kernels
from .config import SimulationConfig
from .neighbours import NeighbourSearch

__all__ = ["InitialState", "species_counts", "initial_state"]


@dataclass(frozen=True)
class InitialState:
    """Positions, radii and box of an initial configuration.

    Attributes
    ----------
    positions : numpy.ndarray, shape (N, 2)
        Centres in ``[0, Lx) x [0, Ly)``.
    radii : numpy.ndarray, shape (N,)
        ``1`` (small) or ``size_ratio`` (large).
    species : numpy.ndarray of int64, shape (N,)
        0 small, 1 large.
    lx, ly : float
        Box edges; ``lx * ly = sum(pi a^2) / phi``.
    phi : float
        The area fraction actually realised.
    min_gap : float
        Smallest surface gap (>= 0: no overlap).
    """

    positions: np.ndarray
    radii: np.ndarray
    species: np.ndarray
    lx: float
    ly: float
    phi: float
    min_gap: float


def species_counts(n: int, size_ratio: float, small_area_fraction: float) -> tuple[int, int]:
    """Numbers of small and large disks giving the area ratio ``zeta``.

    ``n_s / n_l = zeta delta^2 / (1 - zeta)`` (seed 002 eqs 13-14), rounded.

    Examples
    --------
    >>> species_counts(1000, 1.4, 0.5)
    (662, 338)
    """
    zeta = small_area_fraction
    if zeta >= 1.0 or size_ratio == 1.0:
        n_small = n if zeta > 0 else 0
    elif zeta <= 0.0:
        n_small = 0
    else:
        w = zeta * size_ratio ** 2
        n_small = int(round(n * w / (w + 1.0 - zeta)))
    return n_small, n - n_small


def initial_state(config: SimulationConfig, rng: np.random.Generator | None = None,
                  max_iterations: int = 20000) -> InitialState:
    """Random bidisperse disks at area fraction ``phi`` with no overlap.

    Uniform random centres from ``numpy.random.default_rng(seed)``, then
    overlaps are removed by repeated half-overlap pushes along the lines of
    centres (with a 1e-4 relative margin) until no pair overlaps.

    Parameters
    ----------
    config : SimulationConfig
    rng : numpy.random.Generator, optional
        Source of randomness; default ``numpy.random.default_rng(config.seed)``.
    max_iterations : int
        Push iterations before giving up.

    Returns
    -------
    InitialState

    Raises
    ------
    SimulationError
        When the overlaps cannot be removed (``phi`` too close to jamming).

    Notes
    -----
    Each iteration is one O(N) cell-list pass; a few hundred iterations at
    phi = 0.76.
    """
    n = config.n_particles
    n_small, n_large = species_counts(n, config.size_ratio, config.small_area_fraction)
    radii = np.concatenate([np.ones(n_small), np.full(n_large, config.size_ratio)])
    species = np.concatenate([np.zeros(n_small, np.int64), np.ones(n_large, np.int64)])
    area = float(np.sum(np.pi * radii ** 2)) / config.phi
    ly = np.sqrt(area / config.aspect_ratio)
    lx = area / ly
    if rng is None:
        rng = np.random.default_rng(config.seed)
    order = rng.permutation(n)
    radii = radii[order]
    species = species[order]
    positions = rng.random((n, 2)) * np.array([lx, ly])
    search = NeighbourSearch(lx, ly, radii, 0.0)
    push = np.empty((n, 2))
    margin = 1e-4
    for _ in range(max_iterations):
        i, j, b = search.pairs(positions, 0.0)
        if len(i) == 0:
            break
        worst = _kernels.overlap_push(n, i, j, b, radii, margin, push)
        if worst <= 0.0:
            break
        positions += 1.05 * push
        positions -= np.floor(positions / np.array([lx, ly])) * np.array([lx, ly])
    else:
        raise SimulationError(f"could not remove the overlaps of {n} disks at phi = {config.phi} in "
                              f"{max_iterations} iterations; lower phi")
    near = NeighbourSearch(lx, ly, radii, 0.5 * config.size_ratio)
    i, j, b = near.pairs(positions, 0.0)
    gaps = np.sqrt(np.einsum("ij,ij->i", b, b)) - radii[i] - radii[j]
    min_gap = float(gaps.min()) if len(gaps) else float("inf")
    if min_gap < 0:
        raise SimulationError(f"initial state still has an overlap of {-min_gap:g}")
    return InitialState(positions, radii, species, float(lx), float(ly),
                        float(np.sum(np.pi * radii ** 2) / (lx * ly)), min_gap)
