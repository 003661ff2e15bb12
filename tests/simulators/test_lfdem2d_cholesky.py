"""The engine's block sparse Cholesky factorisation against dense linear
algebra and the slow references in tests/naive.py (section "sparse
Cholesky")."""

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import naive
from contactnet.errors import SimulationError, ValidationError
from contactnet.simulators.lfdem2d import _kernels as EK
from contactnet.simulators.lfdem2d.cholesky import BlockCholesky, metis_order
from contactnet.simulators.lfdem2d.cholesky import _kernels as K


def _graph(n, seed, reach=1.6, extra=0):
    """Random points in a periodic square with ~4-6 neighbours each, plus
    ``extra`` random long-range edges; returns (coords, i, j)."""
    rng = np.random.default_rng(seed)
    side = np.sqrt(n)
    x = rng.uniform(0, side, (n, 2))
    d = x[:, None, :] - x[None, :, :]
    d -= side * np.round(d / side)
    r = np.sqrt((d ** 2).sum(-1))
    i, j = np.nonzero(np.triu(r < reach, 1))
    pairs = set(zip(i.tolist(), j.tolist()))
    extra = min(extra, n * (n - 1) // 2 - len(pairs))
    while extra > 0:
        a, b = sorted(rng.choice(n, 2, replace=False).tolist())
        if (a, b) not in pairs:
            pairs.add((a, b))
            extra -= 1
    pairs = sorted(pairs)
    i = np.array([p[0] for p in pairs], np.int64)
    j = np.array([p[1] for p in pairs], np.int64)
    return x, i, j


def _spd_blocks(n, i, j, seed):
    """Blocks of a random SPD matrix: each pair adds a random 6x6 PSD block
    R R^T (split into its diagonal and off-diagonal 3x3 parts), each particle
    a positive diagonal; condition numbers up to ~1e4 as in the engine."""
    rng = np.random.default_rng(seed + 1000)
    diag = np.zeros((n, 3, 3))
    for p in range(n):
        diag[p] = np.diag(rng.uniform(0.5, 2.0, 3))
    off = np.empty((len(i), 3, 3))
    for e in range(len(i)):
        r = rng.normal(size=(6, 6)) * rng.choice([1.0, 30.0, 100.0])
        g = r @ r.T
        diag[i[e]] += g[:3, :3]
        diag[j[e]] += g[3:, 3:]
        off[e] = g[:3, 3:]
    return diag, off


def _factorized(n, i, j, diag, off, coords=None, **kw):
    chol = BlockCholesky(n, **kw)
    chol.factorize(diag, off, i, j, coords)
    return chol


def _factor_dense(chol):
    """The factor L (3N x 3N, new order) rebuilt from the supernode panels."""
    perm, start, end, _ = chol._tree
    struct_ptr, struct, panel_ptr = chol._sym[4], chol._sym[5], chol._sym[8]
    n = chol.n
    lo = np.zeros((3 * n, 3 * n))
    for s in range(len(start)):
        k = 3 * (end[s] - start[s])
        rows = list(range(3 * start[s], 3 * end[s]))
        for u in struct[struct_ptr[s]:struct_ptr[s + 1]]:
            rows += [3 * u, 3 * u + 1, 3 * u + 2]
        panel = chol._panel[panel_ptr[s]:panel_ptr[s + 1]].reshape(len(rows), k)
        lo[np.ix_(rows, range(3 * start[s], 3 * end[s]))] = panel
    return lo


def _dof_perm(perm):
    return (3 * np.asarray(perm)[:, None] + np.arange(3)).ravel()


# ----------------------------------------------------------------------------- solves against dense algebra

@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 70), seed=st.integers(0, 10 ** 6), extra=st.integers(0, 6),
       ordering=st.sampled_from(["metis", "geometric", "geometric-no-coords"]), nrhs=st.sampled_from([0, 1, 3]))
def test_solve_matches_dense_solve(n, seed, extra, ordering, nrhs):
    coords, i, j = _graph(n, seed, extra=extra)
    diag, off = _spd_blocks(n, i, j, seed)
    use_coords = ordering != "geometric-no-coords"
    chol = _factorized(n, i, j, diag, off, coords if use_coords else None,
                       ordering=ordering.replace("-no-coords", ""))
    a = naive.block_matrix_dense(diag, off, i, j)
    rng = np.random.default_rng(seed)
    b = rng.normal(size=(3 * n,) if nrhs == 0 else (3 * n, nrhs))
    x = chol.solve(b)
    assert x.shape == b.shape
    np.testing.assert_allclose(a @ x, b, rtol=0, atol=1e-10 * np.abs(b).max())
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-8, atol=1e-12 * np.abs(x).max())


@pytest.mark.parametrize("ordering", ["metis", "geometric"])
def test_factor_entries_equal_the_dense_cholesky_factor(ordering):
    n = 120
    coords, i, j = _graph(n, 3, extra=3)
    diag, off = _spd_blocks(n, i, j, 3)
    chol = _factorized(n, i, j, diag, off, coords, ordering=ordering)
    dp = _dof_perm(chol._tree[0])
    a = naive.block_matrix_dense(diag, off, i, j)[np.ix_(dp, dp)]
    want = np.linalg.cholesky(a)
    got = _factor_dense(chol)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * np.abs(want).max())


def test_large_problem_uses_blas_fronts_and_stays_exact():
    """Big separators (fronts of hundreds of dofs) go through potrf/trsm/syrk/gemm."""
    n = 1500
    coords, i, j = _graph(n, 11, reach=1.8)
    diag, off = _spd_blocks(n, i, j, 11)
    chol = _factorized(n, i, j, diag, off)
    sizes = np.diff(chol._sym[8])
    assert sizes.max() > 20000          # at least one front far above the loop threshold
    a = naive.block_matrix_dense(diag, off, i, j)
    b = np.random.default_rng(0).normal(size=(3 * n, 3))
    x = chol.solve(b)
    assert np.abs(a @ x - b).max() < 1e-10 * np.abs(b).max()


# ----------------------------------------------------------------------------- ordering and trees against the naive elimination

@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 40), seed=st.integers(0, 10 ** 6), extra=st.integers(0, 5))
def test_elimination_tree_is_the_naive_one_and_postordered(n, seed, extra):
    _, i, j = _graph(n, seed, extra=extra)
    ptr, nbr = K.adjacency(n, i, j)
    order = np.random.default_rng(seed).permutation(n).astype(np.int64)
    perm2, parent = K.elimination_tree(order, ptr, nbr)
    assert sorted(perm2.tolist()) == list(range(n))
    edges = list(zip(i.tolist(), j.tolist()))
    # postordering does not change the fill
    fill = sum(len(r) for r in naive.symbolic_elimination(n, edges, order))
    pattern = naive.symbolic_elimination(n, edges, perm2)
    assert sum(len(r) for r in pattern) == fill
    assert parent.tolist() == naive.elimination_parents(pattern)
    # postorder: every subtree occupies a contiguous range ending at its root
    size = np.ones(n, np.int64)
    for t in range(n):
        if parent[t] >= 0:
            assert parent[t] > t
            size[parent[t]] += size[t]
    for t in range(n):
        if parent[t] >= 0:
            assert parent[t] - size[parent[t]] < t - size[t] + 1


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 40), seed=st.integers(0, 10 ** 6), extra=st.integers(0, 5), relax=st.sampled_from([0, 2]))
def test_supernode_structures_are_the_unions_of_their_column_patterns(n, seed, extra, relax):
    _, i, j = _graph(n, seed, extra=extra)
    ptr, nbr = K.adjacency(n, i, j)
    order = np.random.default_rng(seed).permutation(n).astype(np.int64)
    perm, parent = K.elimination_tree(order, ptr, nbr)
    ar = np.arange(n, dtype=np.int64)
    counts = np.diff(K.symbolic(perm, ar, ar + 1, parent, ptr, nbr, i, j)[4])
    pattern = naive.symbolic_elimination(n, list(zip(i.tolist(), j.tolist())), perm)
    assert counts.tolist() == [len(r) for r in pattern]
    start, end, sn_parent = K.supernodes(parent, counts, relax, 32)
    assert start[0] == 0 and end[-1] == n and np.array_equal(start[1:], end[:-1])
    for s in range(len(start)):
        for t in range(start[s], end[s] - 1):
            assert parent[t] == t + 1                       # a chain of the elimination tree
            if relax == 0:
                assert counts[t] == counts[t + 1] + 1       # fundamental
    status, *_, struct_ptr, struct, _pp, _p, _pa, _f = K.symbolic(perm, start, end, sn_parent, ptr, nbr, i, j)
    assert status == -1
    for s in range(len(start)):
        want = set().union(*[pattern[t] for t in range(start[s], end[s])]) - set(range(start[s], end[s]))
        assert set(struct[struct_ptr[s]:struct_ptr[s + 1]].tolist()) == want


def test_symbolic_reports_a_tree_that_cannot_hold_the_graph():
    # one edge (0, 1) on three particles in natural order: the chain 0 -> 1 holds it, a tree
    # where 0 and 1 are separate roots cannot; nor can a tree whose parent comes first
    i = np.array([0], np.int64)
    j = np.array([1], np.int64)
    ptr, nbr = K.adjacency(3, i, j)
    perm = np.arange(3, dtype=np.int64)
    start = np.array([0, 1, 2], np.int64)
    end = np.array([1, 2, 3], np.int64)
    status = K.symbolic(perm, start, end, np.array([-1, -1, -1], np.int64), ptr, nbr, i, j)[0]
    assert status == 0
    assert K.symbolic(perm, start, end, np.array([1, -1, -1], np.int64), ptr, nbr, i, j)[0] == -1
    assert K.symbolic(perm, start, end, np.array([1, 0, -1], np.int64), ptr, nbr, i, j)[0] == 1
    assert K.symbolic(perm, start, end, np.array([7, -1, -1], np.int64), ptr, nbr, i, j)[0] == 0


@settings(max_examples=30, deadline=None)
@given(n=st.integers(2, 300), seed=st.integers(0, 10 ** 6), leaf=st.sampled_from([1, 4, 8, 32]))
def test_geometric_nested_dissection_separates_exactly(n, seed, leaf):
    coords, i, j = _graph(n, seed, extra=2)
    ptr, nbr = K.adjacency(n, i, j)
    perm, start, end, parent = K.nested_dissection(coords, ptr, nbr, leaf)
    assert sorted(perm.tolist()) == list(range(n))
    assert np.all(start < end) and np.all(np.diff(start) > 0)
    new = np.empty(n, np.int64)
    new[perm] = np.arange(n)
    owner = np.empty(n, np.int64)
    for s in range(len(start)):
        owner[start[s]:end[s]] = s
        assert parent[s] == -1 or parent[s] > s
    # every edge joins a supernode to itself or to one of its ancestors
    for a, b in zip(i, j):
        u, v = sorted((owner[new[a]], owner[new[b]]))
        while u != v and u != -1:
            u = parent[u]
        assert u == v
    # leaves (supernodes without children) are at most leaf_size particles
    has_child = np.zeros(len(start), bool)
    has_child[parent[parent >= 0]] = True
    assert np.all((end - start)[~has_child] <= max(leaf, 1))


@settings(max_examples=60, deadline=None)
@given(nl=st.integers(1, 7), nr=st.integers(1, 7), seed=st.integers(0, 10 ** 6), p=st.floats(0.1, 0.9))
def test_koenig_separator_is_a_minimum_vertex_cover(nl, nr, seed, p):
    rng = np.random.default_rng(seed)
    n = nl + nr
    edges = [(a, nl + b) for a in range(nl) for b in range(nr) if rng.random() < p]
    edges += [(a, b) for a in range(nl) for b in range(a + 1, nl) if rng.random() < 0.3]   # same-side edges
    i = np.array([e[0] for e in edges], np.int64)
    j = np.array([e[1] for e in edges], np.int64)
    ptr, nbr = K.adjacency(n, i, j)
    sub = rng.permutation(n).astype(np.int64)
    sub = np.concatenate([np.sort(sub[sub < nl]), np.sort(sub[sub >= nl])])
    stamp = np.full(n, 1, np.int64)
    side = np.where(np.arange(n) < nl, 1, 2).astype(np.int8)
    local = np.empty(n, np.int64)
    local[sub] = np.arange(n)
    cover = np.zeros(n, np.bool_)
    size = K._min_cover(sub, nl, ptr, nbr, stamp, side, local, 1, cover)
    chosen = set(sub[cover[:n]].tolist())
    crossing = [(a, b) for a, b in edges if (a < nl) != (b < nl)]
    assert all(a in chosen or b in chosen for a, b in crossing)
    assert size == len(chosen) == naive.min_vertex_cover_size(range(nl), range(nl, n), crossing)
    if crossing:
        g = nx.Graph(crossing)
        assert size == len(nx.bipartite.maximum_matching(g, top_nodes={a for a, _ in crossing})) // 2


# ----------------------------------------------------------------------------- reuse between calls, state, errors

def test_order_and_tree_reuse_stay_exact_as_the_graph_changes():
    n = 400
    coords, i, j = _graph(n, 5)
    chol = BlockCholesky(n, ordering="metis", reorder_growth=np.inf)
    rng = np.random.default_rng(5)
    pairs = set(zip(i.tolist(), j.tolist()))
    for step in range(12):
        if step % 3 == 2:       # drop a tenth of the pairs
            pairs = {p for p in pairs if rng.random() > 0.1}
        else:                   # add random pairs (some long-range: the tree cannot hold them)
            for _ in range(4 if step < 6 else 40):
                a, b = sorted(rng.choice(n, 2, replace=False).tolist())
                pairs.add((a, b))
        pl = sorted(pairs)
        ii = np.array([p[0] for p in pl], np.int64)
        jj = np.array([p[1] for p in pl], np.int64)
        diag, off = _spd_blocks(n, ii, jj, step)
        chol.factorize(diag, off, ii, jj)
        a = naive.block_matrix_dense(diag, off, ii, jj)
        b = rng.normal(size=3 * n)
        assert np.abs(a @ chol.solve(b) - b).max() < 1e-10 * np.abs(b).max()
    assert chol.n_orderings == 1                          # one order for every graph
    assert chol.n_retrees + chol.n_trees > 2              # the tree followed the graph
    # a flop growth past reorder_growth re-orders
    chol.reorder_growth = 1.0 + 1e-12
    big = sorted(pairs | {(0, k) for k in range(1, n, 7)})
    ii = np.array([p[0] for p in big], np.int64)
    jj = np.array([p[1] for p in big], np.int64)
    diag, off = _spd_blocks(n, ii, jj, 99)
    chol.factorize(diag, off, ii, jj)
    assert chol.n_orderings == 2


def test_state_roundtrip_gives_bit_identical_factorisations():
    n = 300
    coords, i, j = _graph(n, 8)
    first = BlockCholesky(n, reorder_growth=np.inf)
    diag, off = _spd_blocks(n, i, j, 1)
    first.factorize(diag, off, i, j)
    second = BlockCholesky(n, reorder_growth=np.inf)
    second.set_state(first.get_state())
    with pytest.raises(SimulationError, match="successful factorize"):
        second.solve(np.zeros(3 * n))
    # a changed graph: the kept order (not a fresh one) and a rebuilt tree
    keep = np.arange(len(i)) % 5 != 0
    i2 = np.concatenate([i[keep], [0, 1]])
    j2 = np.concatenate([j[keep], [n - 1, n - 2]])
    diag, off = _spd_blocks(n, i2, j2, 2)
    b = np.random.default_rng(0).normal(size=(3 * n, 3))
    first.factorize(diag, off, i2, j2)
    second.factorize(diag, off, i2, j2)
    assert first.n_orderings == second.n_orderings == 1
    assert np.array_equal(first.solve(b), second.solve(b))
    fresh = BlockCholesky(n, reorder_growth=np.inf)
    fresh.factorize(diag, off, i2, j2)
    assert not np.array_equal(fresh._order, first._order)      # the state is what made them equal
    reset = BlockCholesky(n)
    reset.set_state({})
    reset.factorize(diag, off, i2, j2)
    assert np.abs(naive.block_matrix_dense(diag, off, i2, j2) @ reset.solve(b) - b).max() < 1e-10 * np.abs(b).max()


@pytest.mark.parametrize("damage", ["order_short", "tree_perm_short", "tree_perm_repeat", "end_too_big",
                                    "start_shifted", "parent_backwards", "parent_out_of_range", "no_counters"])
def test_set_state_rejects_inconsistent_arrays(damage):
    n = 120
    coords, i, j = _graph(n, 9)
    diag, off = _spd_blocks(n, i, j, 9)
    state = {k: v.copy() for k, v in _factorized(n, i, j, diag, off).get_state().items()}
    ns = len(state["tree_start"])
    assert ns > 2
    if damage == "order_short":
        state["order"] = state["order"][:-1]
    elif damage == "tree_perm_short":
        state["tree_perm"] = state["tree_perm"][:-1]
    elif damage == "tree_perm_repeat":
        state["tree_perm"][0] = state["tree_perm"][1]
    elif damage == "end_too_big":
        state["tree_end"][-1] = n + 5
    elif damage == "start_shifted":
        state["tree_start"][1] += 1
    elif damage == "parent_backwards":
        state["tree_parent"][ns - 1] = 0
    elif damage == "parent_out_of_range":
        state["tree_parent"][0] = ns + 3
    else:
        del state["counters"]
    with pytest.raises(ValidationError, match="saved solver"):
        BlockCholesky(n).set_state(state)


def test_a_failed_factorisation_leaves_nothing_to_solve_with():
    n = 80
    coords, i, j = _graph(n, 12)
    diag, off = _spd_blocks(n, i, j, 12)
    chol = _factorized(n, i, j, diag, off)
    bad = 4.0 * diag
    bad[7] = -np.eye(3)
    with pytest.raises(SimulationError, match="not positive definite"):
        chol.factorize(bad, 4.0 * off, i, j)
    with pytest.raises(SimulationError, match="successful factorize"):
        chol.solve(np.ones(3 * n))
    chol.factorize(diag, off, i, j)                     # and it recovers
    b = np.ones(3 * n)
    assert np.abs(naive.block_matrix_dense(diag, off, i, j) @ chol.solve(b) - b).max() < 1e-10


def test_not_positive_definite_names_the_particles():
    n = 50
    coords, i, j = _graph(n, 2)
    diag, off = _spd_blocks(n, i, j, 2)
    diag[17] = -np.eye(3)
    with pytest.raises(SimulationError, match=r"not positive definite.*17"):
        _factorized(n, i, j, diag, off)


def test_bad_input_is_named():
    n = 10
    coords, i, j = _graph(n, 4, reach=3.0)
    diag, off = _spd_blocks(n, i, j, 4)
    chol = BlockCholesky(n)
    with pytest.raises(ValidationError, match="diag"):
        chol.factorize(diag[:-1], off, i, j)
    with pytest.raises(ValidationError, match="off"):
        chol.factorize(diag, off[:-1], i, j)
    with pytest.raises(ValidationError, match="'i'"):
        chol.factorize(diag, off, i + n, j)
    with pytest.raises(ValidationError, match=r"two different particles; pair 0 is \(0, 0\)"):
        chol.factorize(diag, off, np.zeros_like(i), np.zeros_like(j))
    bad = diag.copy()
    bad[3, 1, 1] = np.nan
    with pytest.raises(ValidationError, match="non-finite"):
        chol.factorize(bad, off, i, j)
    bad = diag.copy()
    bad[4, 0, 2] += 1.0
    with pytest.raises(ValidationError, match="'diag' block 4 is not symmetric"):
        chol.factorize(bad, off, i, j)
    with pytest.raises(ValidationError, match="coords"):
        chol.factorize(diag, off, i, j, coords[:, :1])
    with pytest.raises(SimulationError, match="successful factorize"):
        chol.solve(np.zeros(3 * n))
    chol.factorize(diag, off, i, j, coords)
    for rhs in (np.zeros(3 * n + 1), np.float64(1.0), np.zeros((3 * n, 2, 2))):
        with pytest.raises(ValidationError, match="rhs"):
            chol.solve(rhs)
    with pytest.raises(ValidationError, match="rhs"):
        chol.solve(np.ones(3 * n) * 1j)
    assert chol.solve(np.zeros((3 * n, 0))).shape == (3 * n, 0)
    with pytest.raises(ValidationError, match="ordering"):
        BlockCholesky(n, ordering="amd")
    for kw in ({"leaf_size": 0}, {"max_extra": -1}, {"reorder_growth": 0.5}, {"reorder_interval": 0}):
        with pytest.raises(ValidationError, match=next(iter(kw))):
            BlockCholesky(n, **kw)
    with pytest.raises(ValidationError, match="'n'"):
        BlockCholesky(0)


def test_metis_order_is_a_permutation_of_every_graph():
    coords, i, j = _graph(200, 6)
    ptr, nbr = K.adjacency(200, i, j)
    perm = metis_order(ptr, nbr)
    assert sorted(perm.tolist()) == list(range(200))
    empty_ptr = np.zeros(6, np.int64)
    assert sorted(metis_order(empty_ptr, np.empty(0, np.int64)).tolist()) == list(range(5))


# ----------------------------------------------------------------------------- the engine's use

def test_engine_blocks_assemble_to_the_naive_resistance_matrix():
    rng = np.random.default_rng(3)
    n, m = 12, 20
    pairs = sorted({tuple(sorted(rng.choice(n, 2, replace=False).tolist())) for _ in range(m)})
    i = np.array([p[0] for p in pairs], np.int64)
    j = np.array([p[1] for p in pairs], np.int64)
    radii = rng.uniform(1.0, 1.4, n)
    blocks = rng.normal(size=(len(i), 6, 6))
    blocks = blocks + blocks.transpose(0, 2, 1)
    diag = np.empty((n, 3, 3))
    off = np.empty((len(i), 3, 3))
    EK.assemble_blocks(n, i, j, blocks, radii, diag, off)
    np.testing.assert_allclose(naive.block_matrix_dense(diag, off, i, j),
                               naive.assemble_dense(n, i, j, blocks, radii), rtol=0, atol=1e-13)


def test_engine_steps_with_cholesky_and_superlu_agree():
    from contactnet.simulators.lfdem2d import Simulation, SimulationConfig

    cfg = SimulationConfig(200, 0.76, rate=1.0, seed=4)
    sims = {}
    for method in ("cholesky", "superlu"):
        sim = Simulation(cfg.replace(solver=method))
        sim.run(0.01, quiet=True)
        sims[method] = sim
    a, b = sims["cholesky"], sims["superlu"]
    assert a.state.step == b.state.step
    d = a.state.positions - b.state.positions
    d -= np.round(d / a.engine.lx) * a.engine.lx
    assert np.abs(d).max() < 1e-8
    data_a = a.engine.step(a.state.copy(), advance=False, check_residual=True)
    data_b = b.engine.step(a.state.copy(), advance=False, check_residual=True)
    assert data_a.residual < 1e-10 and data_b.residual < 1e-10
    np.testing.assert_allclose(data_a.q, data_b.q, rtol=0, atol=1e-9 * np.abs(data_b.q).max())
    assert a.engine.solver.cholesky.n_factorizations > 0 and b.engine.solver.cholesky is None


@pytest.mark.parametrize("damage", ["solver_order", "solver_tree_perm", "solver_tree_parent"])
def test_config_names_the_solver_and_checkpoints_reject_a_broken_solver_state(tmp_path, damage):
    from contactnet.errors import ConfigError, FormatError
    from contactnet.simulators.lfdem2d import Simulation, SimulationConfig, checkpoint_path

    with pytest.raises(ConfigError, match="'solver' must be one of cholesky, superlu"):
        SimulationConfig(50, 0.7, rate=1.0, solver="umfpack")
    cfg = SimulationConfig(64, 0.7, rate=1.0, output_interval=0.01, checkpoint_interval=0.01)
    assert SimulationConfig.from_dict(cfg.to_dict()).solver == "cholesky"
    path = tmp_path / "run.h5"
    Simulation(cfg).run(0.01, store=str(path), quiet=True)
    ckpt = checkpoint_path(str(path))
    with np.load(ckpt) as z:
        arrays = {k: z[k] for k in z.files}
    assert "solver_order" in arrays and "solver_tree_perm" in arrays
    if damage == "solver_tree_parent":
        arrays[damage] = arrays[damage].copy()
        arrays[damage][-1] = 0
    else:
        arrays[damage] = arrays[damage][:-1]
    with open(ckpt, "wb") as fh:
        np.savez(fh, **arrays)
    with pytest.raises(FormatError, match="solver state") as info:
        Simulation.resume(str(path), quiet=True)
    assert "checkpoint" in str(info.value)
