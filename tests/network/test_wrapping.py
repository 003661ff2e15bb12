import numpy as np
from hypothesis import given, settings, strategies as st

from contactnet import Box
from contactnet.generators import triangular_lattice
from contactnet.network import cluster_wrapping

import naive


def _strip(nx, ny, rows):
    """Bonds of a triangular lattice restricted to the given rows (a strip along x)."""
    pos, box, i, j = triangular_lattice(nx, ny, 0.5)
    row = np.arange(nx * ny) // nx
    keep = np.isin(row[i], rows) & np.isin(row[j], rows)
    i, j = i[keep], j[keep]
    return box, i, j, box.minimum_image(pos[j] - pos[i])


def test_strip_wraps_in_x_only():
    box, i, j, b = _strip(8, 8, [2, 3])
    w = cluster_wrapping(64, i, j, b, np.zeros(len(i), int), 1, box)
    assert w.tolist() == [[True, False]]


def test_full_lattice_wraps_both_and_tilted_box():
    pos, box, i, j = triangular_lattice(8, 8, 0.5)
    b = box.minimum_image(pos[j] - pos[i])
    assert cluster_wrapping(64, i, j, b, np.zeros(len(i), int), 1, box).tolist() == [[True, True]]


def test_open_box_never_wraps():
    box, i, j, b = _strip(8, 8, [2, 3])
    open_box = Box(box.lengths, periodic=False)
    assert not cluster_wrapping(64, i, j, b, np.zeros(len(i), int), 1, open_box).any()


def test_small_cluster_does_not_wrap_and_unlabelled_ignored():
    box, i, j, b = _strip(8, 8, [2, 3])
    labels = np.where(np.arange(len(i)) < 3, 0, -1)
    assert cluster_wrapping(64, i, j, b, labels, 1, box).tolist() == [[False, False]]


def test_hinge_nodes_are_walked_per_cluster():
    # two half rings sharing their two end particles: only the union wraps
    box = Box([4.0, 10.0])
    i = np.array([0, 1, 2, 3])
    j = np.array([1, 2, 3, 0])
    b = np.array([[1.0, 0.0]] * 4)  # 0->1->2->3->0 wraps x once
    both = cluster_wrapping(4, i, j, b, np.array([0, 0, 1, 1]), 2, box, shared_nodes=True)
    assert not both.any()
    one = cluster_wrapping(4, i, j, b, np.array([0, 0, 0, 0]), 1, box, shared_nodes=True)
    assert one.tolist() == [[True, False]]


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.floats(-3.0, 3.0))
def test_matches_bfs_on_random_sheared_lattices(seed, tilt):
    rng = np.random.default_rng(seed)
    pos, box0, i, j = triangular_lattice(6, 6, 0.5, 0.05, rng)
    box = Box(box0.lengths, tilt=tilt)
    keep = rng.random(len(i)) < 0.6
    i, j = i[keep], j[keep]
    # positions on the sheared lattice: shift rows so bonds stay short under the tilt
    pos = pos + np.outer(pos[:, 1] / box.lengths[1], [tilt, 0.0])
    b = box.minimum_image(pos[j] - pos[i])
    labels = rng.integers(-1, 3, len(i))
    # random labels put one particle in several clusters: walk (cluster, particle) slots
    got = cluster_wrapping(36, i, j, b, labels, 3, box, shared_nodes=True)
    want = naive.cluster_wrapping_bfs(36, i, j, b, labels, 3, box.matrix, box.periodic)
    assert got.tolist() == want.tolist()
    # connected components (disjoint in particles) need no slots
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components
    _, comp = connected_components(sp.coo_matrix((np.ones(len(i)), (i, j)), shape=(36, 36)), directed=False)
    got = cluster_wrapping(36, i, j, b, comp[i], comp.max() + 1, box)
    want = naive.cluster_wrapping_bfs(36, i, j, b, comp[i], comp.max() + 1, box.matrix, box.periodic)
    assert got.tolist() == want.tolist()
