import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from contactnet import Box, Contacts, Snapshot, classify_contacts, find_contacts, find_neighbours
from contactnet.errors import ValidationError
from contactnet.generators import triangular_lattice

import naive


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.floats(-8.0, 8.0), st.booleans(), st.sampled_from([2, 3]))
def test_cell_list_matches_bruteforce(seed, tilt, periodic_y, d):
    rng = np.random.default_rng(seed)
    n = 60 if d == 2 else 80
    lengths = [8.0, 7.0] if d == 2 else [6.0, 6.0, 5.0]
    box = Box(lengths, periodic=[True, periodic_y] + [True] * (d - 2), tilt=tilt if periodic_y else 0.0)
    pos = rng.uniform(0, 1, (n, d)) * lengths
    radii = rng.uniform(0.3, 0.6, n)
    snap = Snapshot(pos, radii, box)
    i, j, branch, gap = find_neighbours(snap, max_gap=0.2, tol=1e-6)
    got = sorted(zip(i.tolist(), j.tolist()))
    want = naive.contacts_bruteforce(pos, radii, box.matrix, box.periodic, 0.2, 1e-6)
    assert got == sorted(want)
    # branch vectors are minimum images of the position differences
    np.testing.assert_allclose(branch, box.minimum_image(pos[j] - pos[i]), atol=1e-10)


def test_triangular_lattice_contacts_exact():
    pos, box, i, j = triangular_lattice(8, 6, radius=0.5)
    snap = Snapshot(pos, np.full(len(pos), 0.5), box)
    c = find_contacts(snap, tol=1e-9)
    want = {tuple(sorted(p)) for p in zip(i.tolist(), j.tolist())}
    assert {tuple(p) for p in c.pairs.tolist()} == want
    assert np.all(np.abs(c.properties["gap"]) < 1e-9)


def test_sheared_box_contact_across_boundary():
    # particle near the top touches one near the bottom shifted by the tilt
    box = Box([10.0, 10.0], tilt=3.0)
    pos = np.array([[5.0, 9.6], [2.0, 0.4]])  # image of 1 shifted by (tilt, Ly) sits at (5.0, 10.4)
    snap = Snapshot(pos, [0.45, 0.45], box)
    assert find_contacts(snap).pairs.tolist() == [[0, 1]]
    snap2 = Snapshot(pos, [0.45, 0.45], Box([10.0, 10.0]))
    assert len(find_contacts(snap2)) == 0


def test_cutoff_larger_than_box_rejected():
    snap = Snapshot([[0.0, 0.0], [1.0, 1.0]], [2.0, 2.0], Box([5.0, 5.0]))
    with pytest.raises(ValidationError, match="half the box width"):
        find_contacts(snap)


def test_classify_matches_naive():
    rng = np.random.default_rng(3)
    n = 500
    fn = np.abs(rng.normal(size=n))
    fn[:20] = 0.0
    ft = rng.normal(size=(n, 2)) * 0.5
    ft[:10] = 0.0
    c = Contacts(np.zeros(n, np.int64), np.arange(1, n + 1), normal_force=fn, tangential_force=ft)
    for mu in (0.0, 0.5, 1.0, np.inf):
        got = classify_contacts(c, mu).state
        want = [naive.coulomb_state(fn[k], ft[k], mu, 1e-6) for k in range(n)]
        assert got.tolist() == want
    assert set(classify_contacts(c, 0.5).state.tolist()) == {0, 1, 2}


def test_classify_exact_limit_is_sliding():
    c = Contacts([0], [1], normal_force=[2.0], tangential_force=[[1.0, 0.0]])
    assert classify_contacts(c, 0.5).state.tolist() == [1]


def test_classify_needs_forces():
    with pytest.raises(ValidationError, match="normal_force"):
        classify_contacts(Contacts([0], [1]), 0.5)
    with pytest.raises(ValidationError, match="mu"):
        classify_contacts(Contacts([0], [1], normal_force=[1.0], tangential_force=[[0.0, 0.0]]), -1.0)
