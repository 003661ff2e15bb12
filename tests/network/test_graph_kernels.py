"""CSR adjacency, connected components and triangle kernels against naive references and networkx."""

import networkx as nx
import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, strategies as st

from contactnet.errors import ValidationError
from contactnet.network import adjacency_from_pairs, cluster_size_distribution, connected_clusters, count_triangles

import naive


def random_simple_graph(n, density, rng):
    """Each unordered pair an edge with probability ``density``, in random order and orientation."""
    a, b = np.triu_indices(n, 1)
    keep = rng.random(len(a)) < density
    a, b = a[keep], b[keep]
    flip = rng.random(len(a)) < 0.5
    a, b = np.where(flip, b, a), np.where(flip, a, b)
    order = rng.permutation(len(a))
    return a[order].astype(np.int64), b[order].astype(np.int64)


graphs = st.tuples(st.integers(1, 24), st.floats(0.0, 0.6), st.integers(0, 2**31 - 1))


@given(graphs)
def test_csr_matches_dense_adjacency(params):
    n, density, seed = params
    i, j = random_simple_graph(n, density, np.random.default_rng(seed))
    A, Z = adjacency_from_pairs(n, i, j)
    dense = naive.adjacency_dense(n, i, j)
    assert np.array_equal(A.toarray(), dense)
    assert np.array_equal(Z, dense.sum(axis=1))
    for r in range(n):  # rows sorted, as the triangle kernel and scipy's flag promise
        row = A.indices[A.indptr[r]:A.indptr[r + 1]]
        assert np.all(np.diff(row) > 0)
    assert A.has_sorted_indices


@given(graphs)
def test_components_match_naive_canonical_labels(params):
    n, density, seed = params
    i, j = random_simple_graph(n, density * 0.3, np.random.default_rng(seed))
    A, _ = adjacency_from_pairs(n, i, j)
    labels, sizes = connected_clusters(A)
    want_labels, want_sizes = naive.components_canonical(n, i, j)
    assert labels.tolist() == want_labels.tolist()
    assert sizes.tolist() == want_sizes.tolist()


@given(graphs)
def test_triangles_match_bruteforce(params):
    n, density, seed = params
    i, j = random_simple_graph(n, density, np.random.default_rng(seed))
    A, _ = adjacency_from_pairs(n, i, j)
    count, per_node = count_triangles(A)
    want_count, want_per_node = naive.triangles_bruteforce(n, i, j)
    assert count == want_count
    assert per_node.tolist() == want_per_node.tolist()


@pytest.mark.parametrize("seed", range(3))
def test_triangles_and_components_equal_networkx_on_random_graphs(seed):
    rng = np.random.default_rng(seed)
    g = nx.gnm_random_graph(3000, 4500 + 1500 * seed, seed=seed)
    # add a few dense spots so that triangles are plentiful and degrees uneven
    hub_nodes = rng.choice(3000, 40, replace=False)
    g.add_edges_from((int(a), int(b)) for a in hub_nodes for b in hub_nodes if a < b)
    i, j = np.array(g.edges()).T
    A, _ = adjacency_from_pairs(3000, i, j)
    count, per_node = count_triangles(A)
    tri = nx.triangles(g)
    assert per_node.tolist() == [tri[k] for k in range(3000)]
    assert count == sum(tri.values()) // 3
    labels, sizes = connected_clusters(A)
    largest = max(nx.connected_components(g), key=len)
    ours = set(np.flatnonzero(labels == np.argmax(sizes)).tolist())
    assert ours == largest
    assert sorted(sizes.tolist()) == sorted(len(c) for c in nx.connected_components(g))


def test_known_small_graphs():
    # K4: 4 triangles, each node in 3
    i, j = np.triu_indices(4, 1)
    assert count_triangles(adjacency_from_pairs(4, i, j)[0])[0] == 4
    # a star has no triangle and one component; hub-and-spoke degree order handled
    A, Z = adjacency_from_pairs(6, [0] * 5, [1, 2, 3, 4, 5])
    assert count_triangles(A)[0] == 0 and Z.tolist() == [5, 1, 1, 1, 1, 1]
    # wheel W_6: hub + 5-ring, 5 triangles
    ring = np.arange(1, 6)
    A, _ = adjacency_from_pairs(6, np.r_[np.zeros(5, int), ring], np.r_[ring, np.roll(ring, 1)])
    n, per = count_triangles(A)
    assert n == 5 and per.tolist() == [5, 2, 2, 2, 2, 2]
    # labels follow the smallest member; isolated nodes are size-1 clusters
    labels, sizes = connected_clusters(adjacency_from_pairs(6, [5, 1], [2, 4])[0])
    assert labels.tolist() == [0, 1, 2, 3, 1, 2] and sizes.tolist() == [1, 2, 2, 1]


def test_empty_graphs():
    A, Z = adjacency_from_pairs(0, [], [])
    assert A.shape == (0, 0) and len(Z) == 0
    labels, sizes = connected_clusters(A)
    assert len(labels) == 0 and len(sizes) == 0
    A, Z = adjacency_from_pairs(3, [], [])
    assert connected_clusters(A)[1].tolist() == [1, 1, 1]
    assert count_triangles(A)[0] == 0


def test_public_functions_accept_any_symmetric_sparse_and_ignore_the_diagonal():
    i, j = np.triu_indices(4, 1)
    dense = naive.adjacency_dense(4, i, j) * 2.5 + np.eye(4)
    for A in (sp.coo_matrix(dense), sp.csc_matrix(dense), sp.csr_array(dense)):
        assert count_triangles(A)[0] == 4
        assert connected_clusters(A)[1].tolist() == [4]


def test_bad_inputs_raise_validation_errors():
    with pytest.raises(ValidationError, match="itself"):
        adjacency_from_pairs(3, [0, 1], [1, 1])
    with pytest.raises(ValidationError, match="repeated"):
        adjacency_from_pairs(3, [0, 1], [1, 0])
    with pytest.raises(ValidationError, match="'j'"):
        adjacency_from_pairs(3, [0], [3])
    with pytest.raises(ValidationError, match="length"):
        adjacency_from_pairs(3, [0, 1], [1])
    with pytest.raises(ValidationError, match="scipy.sparse"):
        connected_clusters(np.eye(3))
    with pytest.raises(ValidationError, match="square"):
        count_triangles(sp.csr_matrix((3, 4)))
    with pytest.raises(ValidationError, match="not symmetric"):
        connected_clusters(sp.csr_matrix(np.triu(np.ones((3, 3)), 1)))
    with pytest.raises(ValidationError, match="sizes"):
        cluster_size_distribution([0, 2])


def test_size_distribution():
    s, n = cluster_size_distribution(np.array([4, 1, 1, 2, 4, 1]))
    assert s.tolist() == [1, 2, 4] and n.tolist() == [3, 1, 2]
    assert cluster_size_distribution([])[0].size == 0
