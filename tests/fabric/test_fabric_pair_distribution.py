import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import naive
from contactnet import Box, Snapshot
from contactnet.errors import ValidationError
from contactnet.fabric import _kernels, pair_distribution
from contactnet.fabric._common import pair_grid
from contactnet.generators import triangular_lattice


@pytest.mark.parametrize("d", [2, 3])
def test_ideal_gas_tends_to_one(d):
    rng = np.random.default_rng(11)
    n = 6000 if d == 2 else 8000
    L = [40.0, 40.0] if d == 2 else [20.0, 20.0, 20.0]
    box = Box(L, tilt=7.3)
    pos = rng.uniform(0, 1, (n, d)) * L
    species = (rng.random(n) < 0.3).astype(int)
    radii = np.where(species == 1, 0.2, 0.1)
    g = pair_distribution(Snapshot(pos, radii, box, species=species), r_max=8.0 if d == 2 else 5.0, n_r=8, n_theta=4)
    for name in ("all", "SS", "SL", "LL"):
        assert np.all(np.abs(g.g[name][1:] - 1.0) < 0.08), (name, g.g[name])
    # the angle-resolved one too, on the coarse bins
    assert np.all(np.abs(g.g_theta["all"][2:] - 1.0) < 0.08)
    # the exact mean over all separations within r_max: no pair is lost or doubled
    total = sum(g.counts[k].sum() for k in ("SS", "SL", "LL"))
    assert total == g.counts["all"].sum()


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([2, 3]), st.floats(-6.0, 6.0), st.booleans())
def test_histogram_kernel_matches_naive(seed, d, tilt, periodic_y):
    rng = np.random.default_rng(seed)
    L = np.array([9.0, 8.0] if d == 2 else [7.0, 6.0, 6.5])
    per = np.array([True, periodic_y] + [True] * (d - 2))
    box = Box(L, periodic=per, tilt=tilt if periodic_y else 0.0)
    n = 70
    pos = rng.uniform(0, 1, (n, d)) * L
    species = rng.integers(0, 2, n)
    r_max = 0.45 * box.plane_spacings().min()
    n_r, n_theta = 7, 5
    out = np.zeros((2, 2, n_r, n_theta))
    _kernels.pair_histogram(*pair_grid(box, pos, r_max), species, r_max, n_r, n_theta, out)
    want = naive.pair_histogram_naive(pos, box.cell, box.periodic, species, 2, r_max, n_r, n_theta)
    np.testing.assert_array_equal(out, want)


def test_triangular_lattice_peaks():
    pos, box, _, _ = triangular_lattice(20, 20, 0.5)
    snap = Snapshot(pos, np.full(len(pos), 0.5), box)
    g = pair_distribution(snap, r_max=1.45, n_r=10, n_theta=6)   # no bin edge at 1
    k = int(np.argmax(g.g["all"]))
    assert g.r_edges[k] <= 1.0 < g.r_edges[k + 1]
    # six neighbours at distance 1: ordered pairs = 6 N in that bin
    assert g.counts["all"][k].sum() == 6 * len(pos)
    assert g.g["all"][: k].sum() == 0


def test_errors():
    snap = Snapshot(np.random.default_rng(0).uniform(0, 10, (20, 2)), np.full(20, 0.1), Box([10.0, 10.0]))
    with pytest.raises(ValidationError, match="r_max"):
        pair_distribution(snap, r_max=6.0)
    with pytest.raises(ValidationError, match="two particles"):
        pair_distribution(Snapshot([[0.0, 0.0]], [0.1], Box([10.0, 10.0])))


def test_rows_along_x_show_in_g_r_theta():
    # a square lattice, spacing 1: the nearest neighbours lie at theta = 0, 90, 180, 270 degrees only
    n = 20
    x, y = np.meshgrid(np.arange(n) + 0.5, np.arange(n) + 0.5)
    pos = np.stack([x.ravel(), y.ravel()], axis=1)
    snap = Snapshot(pos, np.full(len(pos), 0.5), Box([float(n), float(n)]))
    g = pair_distribution(snap, r_max=1.3, n_r=13, n_theta=8)      # theta bins of 45 degrees from 0
    shell = g.counts["all"][9]                                       # r in [0.9, 1.0): rounding of exactly 1
    shell = shell + g.counts["all"][10]
    assert shell.sum() == 4 * len(pos)
    np.testing.assert_array_equal(shell[[1, 3, 5, 7]], 0)             # no neighbour at 45, 135, ... degrees
    assert np.all(shell[[0, 2, 4, 6]] == len(pos))
