"""Slow, obviously-correct reference versions of every numba kernel.

Each function here is written for clarity, not speed (plain Python loops,
brute force over all pairs and images).  Tests compare the kernels against
them on random inputs.  Sections are per package; keep each section's
functions together.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

# ======================================================================
# core: box geometry and contact search (contactnet/_kernels.py)
# ======================================================================


def minimum_image_bruteforce(dr, cell, periodic, reach=3):
    """Shortest of all images ``dr + H n`` with ``|n_a| <= reach`` on periodic axes.

    Ties are broken towards the image the SPEC rule would choose only up to
    rounding, so callers compare lengths, not vectors, for ties.
    """
    dr = np.asarray(dr, dtype=float)
    d = len(dr)
    ranges = [range(-reach, reach + 1) if periodic[a] else [0] for a in range(d)]
    best = None
    for n in itertools.product(*ranges):
        v = dr + np.asarray(cell) @ np.asarray(n, dtype=float)
        if best is None or v @ v < best @ best - 1e-12:
            best = v
    return best


def minimum_image_rule(dr, cell, periodic):
    """SPEC.md section 1, literally: wrap z, then y (shifting x by the tilt), then x."""
    v = [float(x) for x in dr]
    d = len(v)
    for axis in reversed(range(d)):
        if periodic[axis]:
            n = math.floor(v[axis] / cell[axis][axis] + 0.5)
            for c in range(d):
                v[c] -= n * cell[c][axis]
    return np.array(v)


def contacts_bruteforce(positions, radii, cell, periodic, max_gap, tol):
    """All pairs i < j with gap below ``max_gap + tol * min(a_i, a_j)``, by checking every pair."""
    n = len(positions)
    out = []
    for p in range(n):
        for q in range(p + 1, n):
            dr = minimum_image_bruteforce(np.asarray(positions[q]) - positions[p], cell, periodic, reach=2)
            gap = math.sqrt(dr @ dr) - radii[p] - radii[q]
            if gap < max_gap + tol * min(radii[p], radii[q]):
                out.append((p, q))
    return out


def coulomb_state(fn, ft, mu, eps):
    """One contact's state by the Coulomb rule of SPEC.md section 1."""
    ft_norm = math.sqrt(sum(x * x for x in ft))
    if fn <= 0 and ft_norm == 0:
        return 0
    if mu == 0:
        return 3
    if math.isinf(mu):
        return 2
    return 1 if ft_norm >= mu * max(fn, 0.0) * (1 - eps) else 2


# ======================================================================
# rigidity (contactnet/rigidity/_kernels.py)
# ======================================================================


# ======================================================================
# network (contactnet/network/_kernels.py)
# ======================================================================


def adjacency_dense(n_nodes, i, j):
    """Dense symmetric 0/1 adjacency matrix, one entry per edge and direction."""
    a = np.zeros((n_nodes, n_nodes), dtype=np.int64)
    for p, q in zip(i, j):
        a[p, q] = 1
        a[q, p] = 1
    return a


def components_canonical(n_nodes, i, j):
    """Connected components by repeated flood fill with Python sets.

    Labels are assigned by scanning nodes 0, 1, 2, ...: the first node not
    yet in a component starts the next label.  Returns (labels, sizes).
    """
    neighbours = [set() for _ in range(n_nodes)]
    for p, q in zip(i, j):
        neighbours[int(p)].add(int(q))
        neighbours[int(q)].add(int(p))
    labels = [-1] * n_nodes
    sizes = []
    for start in range(n_nodes):
        if labels[start] >= 0:
            continue
        members = {start}
        frontier = [start]
        while frontier:
            nxt = []
            for a in frontier:
                for b in neighbours[a]:
                    if b not in members:
                        members.add(b)
                        nxt.append(b)
            frontier = nxt
        for m in members:
            labels[m] = len(sizes)
        sizes.append(len(members))
    return np.array(labels, dtype=np.int64), np.array(sizes, dtype=np.int64)


def triangles_bruteforce(n_nodes, i, j):
    """Every triple a < b < c checked for three edges. Returns (count, per-node counts)."""
    edges = {(min(int(p), int(q)), max(int(p), int(q))) for p, q in zip(i, j)}
    per_node = np.zeros(n_nodes, dtype=np.int64)
    count = 0
    for a, b, c in itertools.combinations(range(n_nodes), 3):
        if (a, b) in edges and (b, c) in edges and (a, c) in edges:
            count += 1
            per_node[[a, b, c]] += 1
    return count, per_node


def cluster_wrapping_bfs(n_nodes, i, j, branch, labels, n_labels, cell, periodic):
    """Wrapping per cluster and axis by breadth-first search with unwrapped positions.

    For every cluster separately: walk its bonds from each unvisited particle,
    giving each reached particle an unwrapped position; any bond whose two ends'
    unwrapped positions differ from its branch vector by a lattice translation
    H n with n_a != 0 wraps along axis a.
    """
    d = len(cell)
    inv = np.linalg.inv(np.asarray(cell, dtype=float))
    out = np.zeros((n_labels, d), dtype=bool)
    for lab in range(n_labels):
        edges = [e for e in range(len(i)) if labels[e] == lab]
        adj = {}
        for e in edges:
            adj.setdefault(int(i[e]), []).append((int(j[e]), np.asarray(branch[e], float)))
            adj.setdefault(int(j[e]), []).append((int(i[e]), -np.asarray(branch[e], float)))
        pos = {}
        for start in adj:
            if start in pos:
                continue
            pos[start] = np.zeros(d)
            queue = [start]
            while queue:
                a = queue.pop(0)
                for b, vec in adj[a]:
                    if b not in pos:
                        pos[b] = pos[a] + vec
                        queue.append(b)
        for e in edges:
            disc = pos[int(i[e])] + np.asarray(branch[e], float) - pos[int(j[e])]
            n = inv @ disc
            for c in range(d):
                if periodic[c] and abs(n[c]) > 0.5:
                    out[lab, c] = True
    return out


# ======================================================================
# fabric and stress (contactnet/fabric/_kernels.py)
# ======================================================================


# ======================================================================
# simulators (contactnet/simulators/lfdem2d/_kernels.py)
# ======================================================================
