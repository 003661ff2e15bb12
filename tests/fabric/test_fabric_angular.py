import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import naive
from contactnet import Box, Contacts, Snapshot
from contactnet.errors import ValidationError
from contactnet.fabric import _kernels, angular_distribution
from contactnet.generators import triangular_lattice


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10**6), st.sampled_from([1, 2, 3]), st.sampled_from([7, 12, 72]), st.sampled_from([2, 3]))
def test_angular_kernel_matches_naive(seed, n_species, n_bins, d):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    n_particles = 30
    branch = rng.normal(size=(n, d))
    branch[: n // 4, 1] = 0.0         # exactly along the flow axis (both signs)
    i = rng.integers(0, n_particles, n)
    j = rng.integers(0, n_particles, n)
    codes = rng.integers(0, n_species, n_particles)
    pairs = [(a, b) for a in range(n_species) for b in range(a, n_species)]
    cls = np.array([pairs.index(tuple(sorted((codes[p], codes[q])))) for p, q in zip(i, j)], dtype=np.int64)
    state = rng.integers(0, 4, n)
    out = np.zeros((len(pairs), n_bins))
    _kernels.angular_histogram(branch, i, j, codes, n_species, state, True, n_bins, out)
    want = naive.angular_histogram_naive(branch, cls, state != 0, n_bins, len(pairs))
    np.testing.assert_array_equal(out, want)


def test_species_pairs_and_normalization():
    pos, box, i, j = triangular_lattice(8, 8, 0.5)
    n = len(pos)
    species = np.where(np.arange(n) % 3 == 0, 7, 2)    # labels need not be 0/1
    radii = np.where(species == 7, 0.6, 0.4)            # species 7 is the large one
    snap = Snapshot(pos, radii, box, Contacts(i, j, state=np.full(len(i), 2)), species=species)
    g = angular_distribution(snap)
    assert set(g.values) == {"all", "SS", "SL", "LL"}
    small = species[i] == 2
    large_j = species[j] == 7
    expect = {"SS": np.sum(small & ~large_j), "LL": np.sum(~small & large_j)}
    expect["SL"] = len(i) - expect["SS"] - expect["LL"]
    for k, v in expect.items():
        assert g.n_contacts[k] == v
        assert g.counts[k].sum() == 2 * v
    assert g.n_contacts["all"] == len(i)
    for v in g.values.values():
        assert v.mean() == pytest.approx(1.0)
        # each contact counted at theta and theta + pi
        np.testing.assert_array_equal(v, np.roll(v, 36))
    assert g.edges[0] == 0 and g.edges[-1] == pytest.approx(2 * np.pi) and len(g.centres) == 72
    assert g.width == pytest.approx(np.pi / 36)


def test_direction_convention_counter_clockwise_from_x():
    # a single contact just above +30 degrees: bins [30, 60) and [210, 240) degrees
    pos = np.array([[1.0, 1.0], [1.0 + np.cos(np.pi / 6), 1.0 + np.sin(np.pi / 6)]])
    snap = Snapshot(pos, [0.5, 0.5], Box([10.0, 10.0]), Contacts([0], [1]))
    g = angular_distribution(snap.replace(positions=pos + [[0, 0], [0, 0.01]]), n_bins=12)
    assert np.nonzero(g.counts["all"])[0].tolist() == [1, 7]


def test_errors():
    snap = Snapshot([[0.0, 0.0], [1.0, 0.0]], [0.5, 0.5], Box([10.0, 10.0]), Contacts([0], [1]))
    with pytest.raises(ValidationError, match="n_bins"):
        angular_distribution(snap, n_bins=1)


def test_three_species_are_named_by_label():
    pos, box, i, j = triangular_lattice(6, 6, 0.5)
    species = np.arange(len(pos)) % 3 + 10
    radii = np.array([0.3, 0.5, 0.4])[species - 10]          # radius order: 10 < 12 < 11
    snap = Snapshot(pos, radii, box, Contacts(i, j), species=species)
    g = angular_distribution(snap)
    # names list the smaller species (by mean radius) first, like "SL"
    assert set(g.values) == {"all", "10-10", "10-12", "10-11", "12-12", "12-11", "11-11"}
    assert sum(g.n_contacts[k] for k in g.values if k != "all") == g.n_contacts["all"] == len(i)
    lo = np.minimum(species[i], species[j])
    hi = np.maximum(species[i], species[j])
    assert g.n_contacts["12-11"] == np.sum((lo == 11) & (hi == 12))
