"""The cell structure behind the fabric pair loops (built on the core cell-list blocks)."""

import numpy as np
from hypothesis import given, settings, strategies as st

import naive
from contactnet.fabric import _kernels


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10**6), st.lists(st.integers(1, 4), min_size=2, max_size=3),
       st.lists(st.booleans(), min_size=3, max_size=3))
def test_cell_table_matches_naive(seed, n_cells, periodic):
    d = len(n_cells)
    n_cells = np.array(n_cells, np.int64)
    periodic = np.array(periodic[:d])
    rng = np.random.default_rng(seed)
    frac = rng.uniform(0.0, 1.0, (50, d))
    cell_of, head, order, table = _kernels.cell_table(frac, n_cells, periodic)
    # cells: axis 0 fastest, the same flat index as numpy's on reversed axes
    idx = np.minimum(np.floor(frac * n_cells).astype(np.int64), n_cells - 1)
    want = np.ravel_multi_index(tuple(idx[:, ::-1].T), tuple(n_cells[::-1]))
    np.testing.assert_array_equal(cell_of, want)
    # counting sort: stable order by cell, head the cell boundaries
    np.testing.assert_array_equal(order, np.argsort(want, kind="stable"))
    np.testing.assert_array_equal(head, np.concatenate([[0], np.cumsum(np.bincount(want, minlength=n_cells.prod()))]))
    # neighbour cells: each distinct cell once, -1 only for stencil offsets cut by a wall
    for c, expected in enumerate(naive.cell_neighbours_naive(n_cells, periodic)):
        row = table[c][table[c] >= 0]
        assert len(set(row.tolist())) == len(row)
        assert set(row.tolist()) == expected
