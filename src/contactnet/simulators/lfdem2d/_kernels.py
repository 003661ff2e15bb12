"""numba kernels of the 2D LF-DEM engine: resistance assembly, right-hand
sides, pair forces, stresslets, time stepping, initial-state relaxation.

Generalised coordinates: particle ``p`` owns rows ``3p, 3p+1, 3p+2`` =
``(U_x, U_y, omega)``.  Velocities ``q`` in these kernels are the parts
NOT carried by the imposed shear (``q = q_total - rate * q_affine`` with
``q_affine,p = (y_p, 0, -1/2)``).  Slow references: ``tests/naive.py``
(section "simulators").
"""

from __future__ import annotations

import numpy as np

from contactnet._numba import njit

from .forces._kernels import lubrication_coefficients, pair_block


@njit
def pair_blocks(i, j, radii, gaps, normals, in_contact, delta, damping_per_stiffness, kn, blocks_out):
    """The 6x6 lubrication (+ contact dashpot) block of every pair.

    Contact pairs get a normal dashpot ``gamma = damping_per_stiffness * kn
    * abar`` on top of the squeeze resistance at contact.
    """
    m = i.shape[0]
    coeffs = np.empty(7)
    g = np.empty((6, 6))
    for p in range(m):
        ai = radii[i[p]]
        aj = radii[j[p]]
        lubrication_coefficients(ai, aj, gaps[p], delta, coeffs)
        damp = 0.0
        if in_contact[p]:
            damp = damping_per_stiffness * kn * 0.5 * (ai + aj)
        pair_block(normals[p, 0], normals[p, 1], coeffs, damp, g)
        for r in range(6):
            for c in range(6):
                blocks_out[p, r, c] = g[r, c]


@njit
def assemble_blocks(n, i, j, blocks, radii, diag, off):
    """The resistance matrix as 3x3 blocks: ``diag`` (N, 3, 3) = Stokes drag
    ``a, a, 4/3 a^3`` plus the diagonal blocks of every pair touching the
    particle, ``off`` (M, 3, 3) = block ``A[i, j]`` of each pair."""
    for p in range(n):
        for k in range(3):
            for l in range(3):
                diag[p, k, l] = 0.0
        a = radii[p]
        diag[p, 0, 0] = a
        diag[p, 1, 1] = a
        diag[p, 2, 2] = (4.0 / 3.0) * a * a * a
    for e in range(i.shape[0]):
        for k in range(3):
            for l in range(3):
                diag[i[e], k, l] += blocks[e, k, l]
                diag[j[e], k, l] += blocks[e, 3 + k, 3 + l]
                off[e, k, l] = blocks[e, k, 3 + l]


@njit
def assemble_csr(n, i, j, blocks, radii):
    """Symmetric (3N x 3N) resistance matrix (Stokes + pair blocks) in CSR.

    Stokes drag ``a`` and rotational drag ``4/3 a^3`` (units of 6 pi eta_0)
    on the diagonal.  ``i, j`` are the pairs (each once).  Column indices
    are sorted within each row.  Returns ``(data, indices, indptr)``.
    """
    m = i.shape[0]
    deg = np.ones(n, np.int64)
    for p in range(m):
        deg[i[p]] += 1
        deg[j[p]] += 1
    aptr = np.zeros(n + 1, np.int64)
    for p in range(n):
        aptr[p + 1] = aptr[p] + deg[p]
    acol = np.empty(aptr[n], np.int64)
    apair = np.empty(aptr[n], np.int64)   # pair index, -1 for the diagonal
    aside = np.empty(aptr[n], np.int64)   # 0: row is i of the pair, 1: row is j
    fill = aptr[:-1].copy()
    for p in range(n):
        acol[fill[p]] = p
        apair[fill[p]] = -1
        aside[fill[p]] = 0
        fill[p] += 1
    for p in range(m):
        a = i[p]
        b = j[p]
        acol[fill[a]] = b
        apair[fill[a]] = p
        aside[fill[a]] = 0
        fill[a] += 1
        acol[fill[b]] = a
        apair[fill[b]] = p
        aside[fill[b]] = 1
        fill[b] += 1
    # sort each particle's block columns (insertion sort: few neighbours)
    for p in range(n):
        for s in range(aptr[p] + 1, aptr[p + 1]):
            c = acol[s]
            pp = apair[s]
            sd = aside[s]
            t = s - 1
            while t >= aptr[p] and acol[t] > c:
                acol[t + 1] = acol[t]
                apair[t + 1] = apair[t]
                aside[t + 1] = aside[t]
                t -= 1
            acol[t + 1] = c
            apair[t + 1] = pp
            aside[t + 1] = sd
    nnz = 9 * aptr[n]
    data = np.zeros(nnz, np.float64)
    indices = np.empty(nnz, np.int64)
    indptr = np.empty(3 * n + 1, np.int64)
    for p in range(n):
        nb = deg[p]
        base = 9 * aptr[p]
        for k in range(3):
            row = 3 * p + k
            start = base + 3 * nb * k
            indptr[row] = start
            for s in range(nb):
                col_block = acol[aptr[p] + s]
                pr = apair[aptr[p] + s]
                sd = aside[aptr[p] + s]
                for l in range(3):
                    pos = start + 3 * s + l
                    indices[pos] = 3 * col_block + l
                    if pr < 0:
                        val = 0.0
                        if k == l:
                            a = radii[p]
                            val = a if k < 2 else (4.0 / 3.0) * a * a * a
                        # diagonal blocks of every pair touching p
                        for s2 in range(aptr[p], aptr[p + 1]):
                            pr2 = apair[s2]
                            if pr2 < 0:
                                continue
                            off = 3 * aside[s2]
                            val += blocks[pr2, off + k, off + l]
                        data[pos] = val
                    else:
                        roff = 3 * sd
                        coff = 3 - roff
                        data[pos] = blocks[pr, roff + k, coff + l]
    indptr[3 * n] = nnz
    return data, indices, indptr


@njit
def affine_rhs(n, i, j, branch, blocks, out):
    """Generalised force per unit shear rate from lubrication on the affine
    motion: ``out = -sum_pairs G q_aff``, with ``q_aff`` = (0, 0, -1/2) on i
    and ``(r_ij,y, 0, -1/2)`` on j (the Lees–Edwards consistent relative
    affine velocity; G ignores the common part)."""
    for r in range(3 * n):
        out[r] = 0.0
    m = i.shape[0]
    e = np.empty(6)
    for p in range(m):
        e[0] = 0.0
        e[1] = 0.0
        e[2] = -0.5
        e[3] = branch[p, 1]
        e[4] = 0.0
        e[5] = -0.5
        for r in range(6):
            acc = 0.0
            for c in range(6):
                acc += blocks[p, r, c] * e[c]
            node = i[p] if r < 3 else j[p]
            out[3 * node + (r % 3)] -= acc


@njit
def pair_force_rhs(n, i, j, normals, radii, normal_mag, tangential, out):
    """Generalised force (force and torque on every particle) of pair forces.

    On i by j: ``-normal_mag n + tangential``; on j the opposite force.
    Torques from a tangential force at the contact points: ``a_i f_t`` on
    i and ``a_j f_t`` on j (``f_t = tangential . t``).  Pass a zero
    ``tangential`` for central forces.
    """
    for r in range(3 * n):
        out[r] = 0.0
    m = i.shape[0]
    for p in range(m):
        a = i[p]
        b = j[p]
        nx = normals[p, 0]
        ny = normals[p, 1]
        fx = -normal_mag[p] * nx + tangential[p, 0]
        fy = -normal_mag[p] * ny + tangential[p, 1]
        ft = -ny * tangential[p, 0] + nx * tangential[p, 1]
        out[3 * a] += fx
        out[3 * a + 1] += fy
        out[3 * a + 2] += radii[a] * ft
        out[3 * b] -= fx
        out[3 * b + 1] -= fy
        out[3 * b + 2] += radii[b] * ft


@njit
def _pair_velocity(a, b, shear_y, q, rate, v):
    """Generalised velocity ``(U_a, Omega_a, U_b, Omega_b)`` of pair (a, b) into ``v`` (6,): the
    non-affine ``q`` (3N,) plus ``rate`` times the Lees-Edwards affine motion seen from ``a``
    (x velocity ``rate * shear_y`` of ``b``, ``shear_y`` the branch's y component; spin ``-rate / 2``)."""
    v[0] = q[3 * a]
    v[1] = q[3 * a + 1]
    v[2] = q[3 * a + 2] - 0.5 * rate
    v[3] = q[3 * b] + rate * shear_y
    v[4] = q[3 * b + 1]
    v[5] = q[3 * b + 2] - 0.5 * rate


@njit
def _block_force(blocks, p, v, out):
    """Force ON i of pair ``p``, ``-(blocks[p] @ v)[:2]``, into ``out`` (2,)."""
    for r in range(2):
        acc = 0.0
        for c in range(6):
            acc += blocks[p, r, c] * v[c]
        out[r] = -acc


@njit
def pair_lubrication_forces(i, j, branch, blocks, q, rate, out):
    """Lubrication (+dashpot) force ON i BY j, shape (M, 2), for velocities
    ``q`` (non-affine part, (3N,)) plus ``rate`` times the affine motion."""
    m = i.shape[0]
    v = np.empty(6)
    f = np.empty(2)
    for p in range(m):
        _pair_velocity(i[p], j[p], branch[p, 1], q, rate, v)
        _block_force(blocks, p, v, f)
        out[p, 0] = f[0]
        out[p, 1] = f[1]


@njit
def pair_stresslets(n, i, j, branch, force, out):
    """Per-particle stresslets ``S_p = 1/2 sum_pairs r_ij (x) F_ij`` (SPEC.md
    section 4) into ``out`` (N, 2, 2), each pair shared equally."""
    for p in range(n):
        out[p, 0, 0] = 0.0
        out[p, 0, 1] = 0.0
        out[p, 1, 0] = 0.0
        out[p, 1, 1] = 0.0
    m = i.shape[0]
    for p in range(m):
        for r in range(2):
            for c in range(2):
                s = 0.5 * branch[p, r] * force[p, c]
                out[i[p], r, c] += s
                out[j[p], r, c] += s


@njit
def update_stretch(i, j, normals, radii, in_contact, q, rate, branch, dt, stretch):
    """Advance every contact's tangential stretch by the relative tangential
    velocity of j's contact point with respect to i's, times ``dt``:
    ``s = t.(U_j - U_i) - a_i omega_i - a_j omega_j`` (total velocities)."""
    m = i.shape[0]
    for p in range(m):
        if not in_contact[p]:
            continue
        a = i[p]
        b = j[p]
        tx = -normals[p, 1]
        ty = normals[p, 0]
        dux = q[3 * b] - q[3 * a] + rate * branch[p, 1]
        duy = q[3 * b + 1] - q[3 * a + 1]
        wi = q[3 * a + 2] - 0.5 * rate
        wj = q[3 * b + 2] - 0.5 * rate
        s = tx * dux + ty * duy - radii[a] * wi - radii[b] * wj
        stretch[p, 0] += s * tx * dt
        stretch[p, 1] += s * ty * dt


@njit
def advance_positions(positions, q, rate, dt, lx, ly, tilt_new):
    """Euler step ``r += (U + rate y e_x) dt`` and Lees–Edwards wrapping
    with the tilt after the step (crossing y = Ly shifts x by -tilt)."""
    n = positions.shape[0]
    for p in range(n):
        x = positions[p, 0] + (q[3 * p] + rate * positions[p, 1]) * dt
        y = positions[p, 1] + q[3 * p + 1] * dt
        if y >= ly:
            y -= ly
            x -= tilt_new
        elif y < 0.0:
            y += ly
            x += tilt_new
        x -= np.floor(x / lx) * lx
        positions[p, 0] = x
        positions[p, 1] = y


@njit
def overlap_push(n, i, j, branch, radii, margin, out):
    """Displacements separating every overlapping pair (half the overlap
    each, along the line of centres), for the initial-state relaxation.
    Returns the largest overlap found."""
    for p in range(n):
        out[p, 0] = 0.0
        out[p, 1] = 0.0
    worst = 0.0
    m = i.shape[0]
    for p in range(m):
        bx = branch[p, 0]
        by = branch[p, 1]
        r = np.sqrt(bx * bx + by * by)
        ov = (radii[i[p]] + radii[j[p]]) * (1.0 + margin) - r
        if ov > 0.0:
            if ov > worst:
                worst = ov
            if r == 0.0:
                bx = 1.0
                by = 0.0
                r = 1.0
            s = 0.5 * ov / r
            out[i[p], 0] -= s * bx
            out[i[p], 1] -= s * by
            out[j[p], 0] += s * bx
            out[j[p], 1] += s * by
    return worst


@njit
def pair_geometry(i, j, branch, radii, cutoff, keep_out, dist_out, gaps_out, normals_out):
    """Distance, reduced gap ``h = 2 (r - a_i - a_j)/(a_i + a_j)`` and unit
    normal of every pair; ``keep_out[p]`` is ``h < cutoff``.  Returns the
    number of kept pairs."""
    m = i.shape[0]
    kept = 0
    for p in range(m):
        bx = branch[p, 0]
        by = branch[p, 1]
        r = np.sqrt(bx * bx + by * by)
        asum = radii[i[p]] + radii[j[p]]
        h = 2.0 * (r - asum) / asum
        dist_out[p] = r
        gaps_out[p] = h
        normals_out[p, 0] = bx / r
        normals_out[p, 1] = by / r
        keep_out[p] = h < cutoff
        if h < cutoff:
            kept += 1
    return kept


@njit
def _dashpot_force(a, b, bry, nx, ny, gamma, q, rate, out):
    """Normal dashpot force on i by j (vector) for velocities q (+ rate affine)."""
    dux = q[3 * b] - q[3 * a] + rate * bry
    duy = q[3 * b + 1] - q[3 * a + 1]
    s = gamma * (dux * nx + duy * ny)
    out[0] = s * nx
    out[1] = s * ny


@njit
def stress_parts(i, j, branch, normals, blocks, q_h, q_c, q_r, fn_spring, ft, fr, gamma, out):
    """The six (2, 2) virials ``sum r_ij (x) F_ij`` (engine units) that make
    up the stress, into ``out`` (6, 2, 2):

    0. lubrication driven by the shear (``q_h`` + affine, per unit rate),
    1. contact spring forces + lubrication driven by them (``q_c``),
    2. repulsive forces + lubrication driven by them (``q_r``),
    3-5. the contact dashpot part of 0-2 (already included in 0-2).
    """
    for k in range(6):
        for r in range(2):
            for c in range(2):
                out[k, r, c] = 0.0
    m = i.shape[0]
    v = np.empty(6)
    f = np.empty(2)
    d = np.empty(2)
    for p in range(m):
        a = i[p]
        b = j[p]
        bx = branch[p, 0]
        by = branch[p, 1]
        nx = normals[p, 0]
        ny = normals[p, 1]
        for part in range(3):
            if part == 0:
                q = q_h
                rate = 1.0
            elif part == 1:
                q = q_c
                rate = 0.0
            else:
                q = q_r
                rate = 0.0
            _pair_velocity(a, b, by, q, rate, v)
            _block_force(blocks, p, v, f)
            if part == 1:
                f[0] += -fn_spring[p] * nx + ft[p, 0]
                f[1] += -fn_spring[p] * ny + ft[p, 1]
            elif part == 2:
                f[0] += -fr[p] * nx
                f[1] += -fr[p] * ny
            out[part, 0, 0] += bx * f[0]
            out[part, 0, 1] += bx * f[1]
            out[part, 1, 0] += by * f[0]
            out[part, 1, 1] += by * f[1]
            if gamma[p] > 0.0:
                _dashpot_force(a, b, by, nx, ny, gamma[p], q, rate, d)
                out[3 + part, 0, 0] += bx * d[0]
                out[3 + part, 0, 1] += bx * d[1]
                out[3 + part, 1, 0] += by * d[0]
                out[3 + part, 1, 1] += by * d[1]


@njit
def pair_outputs(i, j, branch, normals, blocks, q, rate, gamma, radii, in_contact, lub_out, fn_dash_out):
    """Lubrication force ON i BY j without the dashpot (M, 2), dashpot normal
    force magnitude (M,) (> 0 repulsive), for the total velocity; returns the
    largest sliding speed at a contact point."""
    m = i.shape[0]
    v = np.empty(6)
    d = np.empty(2)
    f = np.empty(2)
    slide_max = 0.0
    for p in range(m):
        a = i[p]
        b = j[p]
        _pair_velocity(a, b, branch[p, 1], q, rate, v)
        nx = normals[p, 0]
        ny = normals[p, 1]
        _dashpot_force(a, b, branch[p, 1], nx, ny, gamma[p], q, rate, d)
        _block_force(blocks, p, v, f)
        for r in range(2):
            lub_out[p, r] = f[r] - d[r]
        fn_dash_out[p] = -(d[0] * nx + d[1] * ny)
        if in_contact[p]:
            tx = -ny
            ty = nx
            s = tx * (v[3] - v[0]) + ty * (v[4] - v[1]) - radii[a] * v[2] - radii[b] * v[5]
            if abs(s) > slide_max:
                slide_max = abs(s)
    return slide_max
