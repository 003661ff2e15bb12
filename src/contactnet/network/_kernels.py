"""numba kernels of :mod:`contactnet.network` (raw arrays in, preallocated arrays out)."""

from __future__ import annotations

import numpy as np

from .._numba import njit


@njit
def _find(parent, offset, x, tmp):
    """Root of ``x`` in a weighted union-find; ``offset[x]`` becomes ``u_x - u_root``.

    Iterative with full path compression (no recursion, whatever the depth).
    ``tmp`` is a scratch int64 array of length >= the number of slots.
    """
    d = offset.shape[1]
    n_path = 0
    r = x
    while parent[r] != r:
        tmp[n_path] = r
        n_path += 1
        r = parent[r]
    # walk back from the node nearest the root, accumulating offsets to the root
    for k in range(n_path - 2, -1, -1):
        node = tmp[k]
        up = tmp[k + 1]
        for a in range(d):
            offset[node, a] += offset[up, a]
    for k in range(n_path):
        parent[tmp[k]] = r
    return r


@njit
def wrapping_kernel(slot_i, slot_j, branch, label, n_slots, n_labels, cell_inv, periodic, out_wraps):
    """Which labelled clusters wrap the periodic box, per axis (SPEC.md section 2).

    Each edge ``e`` joins slots ``slot_i[e]`` and ``slot_j[e]`` (a slot is a
    (cluster, particle) pair, so that a hinge particle shared by two clusters
    is walked separately in each) with branch vector ``branch[e]``.  A weighted
    union-find keeps, per slot, its unwrapped position relative to its root.
    An edge that closes a loop with a non-zero lattice translation
    ``u_i + b - u_j = H n`` wraps the box along every axis with ``n_a != 0``.
    Edges with ``label < 0`` are skipped.  ``out_wraps`` is (n_labels, d) bool.
    Time O(E alpha(E)).
    """
    d = branch.shape[1]
    parent = np.arange(n_slots)
    rank = np.zeros(n_slots, np.int64)
    offset = np.zeros((n_slots, d))
    tmp = np.empty(n_slots, np.int64)
    disc = np.empty(d)
    for e in range(slot_i.shape[0]):
        lab = label[e]
        if lab < 0:
            continue
        a = slot_i[e]
        b = slot_j[e]
        ra = _find(parent, offset, a, tmp)
        rb = _find(parent, offset, b, tmp)
        if ra == rb:
            # position of b predicted through this edge minus its known position
            for c in range(d):
                disc[c] = offset[a, c] + branch[e, c] - offset[b, c]
            for c in range(d):
                s = 0.0
                for k in range(d):
                    s += cell_inv[c, k] * disc[k]
                if periodic[c] and np.abs(s) > 0.5:
                    out_wraps[lab, c] = True
        else:
            # attach rb below ra: u_rb - u_ra = u_a + branch - u_b
            if rank[ra] < rank[rb]:
                parent[ra] = rb
                for c in range(d):
                    offset[ra, c] = offset[b, c] - offset[a, c] - branch[e, c]
            else:
                parent[rb] = ra
                for c in range(d):
                    offset[rb, c] = offset[a, c] + branch[e, c] - offset[b, c]
                if rank[ra] == rank[rb]:
                    rank[ra] += 1
