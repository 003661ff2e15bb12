"""Frictional contact network of one snapshot, stage by stage: graph, clusters, triangles, wrapping.

Run ``python benchmarks/bench_network.py`` (``--quick`` for 10^5 disks).  The
snapshot is ``jittered_lattice_network(N, 0.6)`` (about 2 N contacts, 60 %
non-sliding).  Every kernel is compiled and warmed up on the full input, then
each stage and the whole :func:`contactnet.network.frictional_network` call
are timed ``--repeat`` times (median and minimum reported; the machine is
often shared, so the minimum is the better estimate of the unloaded cost).
Target (issue 4): well under 1 s at N = 10^6 on one core.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import time

import numpy as np


def _timed(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--quick", action="store_true", help="N = 10^5 instead of 10^6")
    p.add_argument("--repeat", type=int, default=7)
    args = p.parse_args(argv)

    from contactnet.generators import jittered_lattice_network
    from contactnet.network import cluster_wrapping, frictional_network
    from contactnet.network.clusters import _components, _triangles
    from contactnet.network.graph import _csr_arrays, branch_vectors_of, frictional_contacts

    n = 10**5 if args.quick else 10**6
    snap = jittered_lattice_network(n, 0.6, seed=1)
    c = snap.contacts
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"python {platform.python_version()}; N = {snap.n_particles}, N_c = {len(c)}; "
          f"median / min of {args.repeat} runs after JIT warm-up")
    print(f"{'case':<48} {'median s':>9} {'min s':>9}")
    for include_sliding in (False, True):
        rows = frictional_contacts(snap, include_sliding)
        i = np.ascontiguousarray(c.i[rows])
        j = np.ascontiguousarray(c.j[rows])
        indptr, indices = _csr_arrays(snap.n_particles, i, j)
        labels, sizes = _components(indptr, indices)
        branch = branch_vectors_of(snap, rows)
        stages = [
            ("select frictional contacts", lambda: frictional_contacts(snap, include_sliding)),
            ("CSR adjacency (sorted rows)", lambda: _csr_arrays(snap.n_particles, i, j)),
            ("connected clusters (BFS)", lambda: _components(indptr, indices)),
            ("triangles (forward algorithm)", lambda: _triangles(indptr, indices)),
            ("wrapping per cluster (union-find)",
             lambda: cluster_wrapping(snap.n_particles, i, j, branch, labels[i], len(sizes), snap.box)),
            ("frictional_network (everything)", lambda: frictional_network(snap, include_sliding)),
        ]
        print(f"-- include_sliding={include_sliding}: E = {len(rows)} frictional contacts")
        for name, fn in stages:
            fn()
            med, best = _timed(fn, args.repeat)
            print(f"  {name:<46} {med:9.3f} {best:9.3f}")
    print(f"peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB "
          f"(includes the snapshot itself)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
