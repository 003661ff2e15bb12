"""Perfect crystal lattices for the bond-order known-answer tests."""

import numpy as np

from contactnet import Box, Snapshot


def _tile(basis, cell_lengths, reps):
    grid = np.stack(np.meshgrid(*[np.arange(r) for r in reps], indexing="ij"), -1).reshape(-1, 3)
    pos = (grid[:, None, :] + np.asarray(basis)[None, :, :]) * np.asarray(cell_lengths)
    return pos.reshape(-1, 3), Box(np.asarray(cell_lengths) * np.asarray(reps))


def fcc(reps=3, a=1.0):
    """fcc with cubic cell a; nearest neighbours at a / sqrt 2 (12), next at a (6)."""
    basis = [[0, 0, 0], [0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]]
    pos, box = _tile(basis, [a, a, a], [reps] * 3)
    return Snapshot(pos, np.full(len(pos), a / 2 ** 0.5 / 2), box)


def bcc(reps=4, a=1.0):
    """bcc with cubic cell a; 8 neighbours at a sqrt(3)/2, next 6 at a."""
    pos, box = _tile([[0, 0, 0], [0.5, 0.5, 0.5]], [a, a, a], [reps] * 3)
    return Snapshot(pos, np.full(len(pos), a * 3 ** 0.5 / 4), box)


def hcp(reps=(4, 3, 3), a=1.0):
    """hcp (ideal c/a) in an orthorhombic cell a x sqrt(3) a x sqrt(8/3) a, 4 atoms; 12 neighbours at a."""
    basis = [[0, 0, 0], [0.5, 0.5, 0], [0.5, 5 / 6, 0.5], [0, 1 / 3, 0.5]]
    pos, box = _tile(basis, [a, 3 ** 0.5 * a, (8 / 3) ** 0.5 * a], reps)
    return Snapshot(pos, np.full(len(pos), a / 2), box)
