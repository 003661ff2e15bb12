"""Contact networks the package makes itself: for the demo, tests and benchmarks.

These are synthetic snapshots with a known construction, not simulations.
"""

from __future__ import annotations

import numpy as np

from ._validation import check_scalar
from .box import Box
from .errors import ValidationError
from .snapshot import NON_SLIDING, SLIDING, Contacts, Snapshot

__all__ = ["triangular_lattice", "jittered_lattice_network"]


def triangular_lattice(nx: int, ny: int, radius: float = 0.5, jitter: float = 0.0, seed=None):
    """Positions and nearest-neighbour bonds of a periodic triangular lattice.

    Parameters
    ----------
    nx, ny : int
        Particles per row and number of rows (``ny`` even so that the lattice
        is periodic; both >= 3).
    radius : float
        Disk radius; the lattice spacing is ``2 * radius`` (touching disks).
    jitter : float
        Random displacement of each particle, uniform in a disk of this radius
        (fraction of the spacing), to make positions generic.
    seed : int or numpy.random.Generator, optional

    Returns
    -------
    positions : numpy.ndarray, shape (nx * ny, 2)
    box : Box
        Periodic, ``Lx = nx * 2a``, ``Ly = ny * sqrt(3) * a``.
    i, j : numpy.ndarray of int64, shape (3 * nx * ny,)
        Each nearest-neighbour bond once.
    """
    if nx < 3 or ny < 3 or ny % 2:
        raise ValidationError(f"triangular_lattice needs nx >= 3 and even ny >= 4 (got nx={nx}, ny={ny})")
    rng = np.random.default_rng(seed)
    spacing = 2.0 * radius
    col, row = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    col = col.ravel()
    row = row.ravel()
    x = spacing * (col + 0.5 * (row % 2))
    y = spacing * np.sqrt(3) / 2 * row
    pos = np.stack([x, y], axis=1)
    if jitter:
        ang = rng.uniform(0, 2 * np.pi, len(pos))
        rad = jitter * spacing * np.sqrt(rng.uniform(0, 1, len(pos)))
        pos += np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
    box = Box([nx * spacing, ny * spacing * np.sqrt(3) / 2])

    def idx(c, r):
        return (r % ny) * nx + (c % nx)

    odd = row % 2
    i = np.concatenate([idx(col, row)] * 3)
    j = np.concatenate([idx(col + 1, row),                 # east
                        idx(col + odd, row + 1),           # north-east
                        idx(col + odd - 1, row + 1)])      # north-west
    return pos, box, i.astype(np.int64), j.astype(np.int64)


def jittered_lattice_network(n_particles: int, p_nonsliding: float, z_target: float = 4.0, jitter: float = 0.05,
                             seed=None) -> Snapshot:
    """A frictional contact network on a jittered triangular lattice.

    Each of the six lattice bonds is kept with probability ``z_target / 6``
    (mean contact number ``z_target``), and each kept contact is non-sliding
    with probability ``p_nonsliding``, sliding otherwise.  Near
    ``p ~ 0.45-0.55`` at ``z ~ 4`` the rigid clusters percolate: the standard
    stress test for the pebble game.

    Parameters
    ----------
    n_particles : int
        Approximate N; rounded to a lattice ``nx x ny`` with even ``ny``.
    p_nonsliding : float
        Probability that a contact is non-sliding, in [0, 1].
    z_target : float
        Mean contacts per particle, in (0, 6].
    jitter : float
        Position jitter as a fraction of the spacing.
    seed : int, optional

    Returns
    -------
    Snapshot
        Periodic box, radii 0.5, contacts with ``state`` 1 or 2 and branch
        vectors of the (jittered) lattice.
    """
    p = check_scalar(p_nonsliding, "p_nonsliding", nonnegative=True)
    z = check_scalar(z_target, "z_target", positive=True)
    if p > 1 or z > 6:
        raise ValidationError(f"need 0 <= p_nonsliding <= 1 and 0 < z_target <= 6 (got {p}, {z})")
    rng = np.random.default_rng(seed)
    side = max(int(round(np.sqrt(n_particles))), 4)
    ny = side + (side % 2)
    nx = max(int(round(n_particles / ny)), 3)
    pos, box, i, j = triangular_lattice(nx, ny, 0.5, jitter, rng)
    keep = rng.random(len(i)) < z / 6.0
    i, j = i[keep], j[keep]
    state = np.where(rng.random(len(i)) < p, NON_SLIDING, SLIDING).astype(np.int64)
    branch = box.minimum_image(pos[j] - pos[i])
    return Snapshot(pos, np.full(len(pos), 0.5), box, Contacts(i, j, state=state, branch=branch))
