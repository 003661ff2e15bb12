"""The engine's Lees–Edwards neighbour search against the package's contact search, on
boxes of every aspect ratio (a y-face spacing taken from Lx once missed half the pairs
whenever Lx > Ly)."""

import numpy as np
import pytest

from contactnet import Box, Snapshot, find_neighbours
from contactnet.simulators.lfdem2d import SimulationConfig
from contactnet.simulators.lfdem2d.initial import initial_state
from contactnet.simulators.lfdem2d.neighbours import NeighbourSearch


@pytest.mark.parametrize("lx, ly", [(40.0, 10.0), (10.0, 40.0), (20.0, 20.0), (31.0, 13.0)])
@pytest.mark.parametrize("tilt", [0.0, 3.7, -11.2])
def test_pairs_match_find_neighbours(lx, ly, tilt):
    rng = np.random.default_rng(int(lx * 7 + ly + 100 * abs(tilt)))
    n = 400
    pos = rng.uniform(0, 1, (n, 2)) * [lx, ly]
    radii = rng.choice([0.5, 0.7], n)
    search = NeighbourSearch(lx, ly, radii, 0.5)
    i, j, b = search.pairs(pos, tilt)
    snap = Snapshot(pos, radii, Box([lx, ly], tilt=tilt))
    ri, rj, rb, _ = find_neighbours(snap, max_gap=0.5, tol=0.0)
    assert sorted(zip(i.tolist(), j.tolist())) == sorted(zip(ri.tolist(), rj.tolist()))
    np.testing.assert_allclose(b, snap.box.minimum_image(pos[j] - pos[i]), atol=1e-10)


@pytest.mark.parametrize("aspect", [1.6, 2.0])
def test_elongated_initial_state_has_no_overlap(aspect):
    cfg = SimulationConfig(128, 0.7, rate=1.0, aspect_ratio=aspect, seed=3)
    state = initial_state(cfg)
    snap = Snapshot(state.positions, state.radii, Box([state.lx, state.ly]))
    _, _, _, gap = find_neighbours(snap, max_gap=0.0, tol=0.0)
    assert len(gap) == 0 or gap.min() >= -1e-9
