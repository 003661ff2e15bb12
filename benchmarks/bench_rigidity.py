"""Benchmark of contactnet.rigidity.rigid_clusters on frictional networks through the rigidity transition.

Networks: ``contactnet.generators.jittered_lattice_network`` (periodic jittered
triangular lattice, z ~ 4), a fraction p of the contacts non-sliding (two
pebble-game edges), the rest sliding (one edge).  Near p ~ 0.45-0.55 the
largest rigid cluster spans the box.

Each (N, p) case runs in a fresh subprocess: the kernels are compiled (or
loaded from numba's cache) on a tiny network first, then ``rigid_clusters``
is timed ``--repeats`` times and the median reported (wall clock, and the
process CPU time, which is the steadier figure on a shared machine), together
with the pebble-game part alone (wall) and the peak resident set size of the
process (``resource.getrusage``, which includes building the network).

Usage::

    python benchmarks/bench_rigidity.py            # N = 1e4, 1e5, 1e6
    python benchmarks/bench_rigidity.py --quick    # N = 1e4, 1e5
    python benchmarks/bench_rigidity.py --sizes 1e5 --p 0.5 --model central
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time

P_VALUES = (0.3, 0.45, 0.5, 0.55, 0.7, 1.0)
TARGETS = {10_000: None, 100_000: 2.0, 1_000_000: 60.0}


def run_case(n: int, p: float, repeats: int, model: str, seed: int) -> dict:
    import numpy as np

    from contactnet.generators import jittered_lattice_network
    from contactnet.rigidity import pebble_game, rigid_clusters
    from contactnet.rigidity.clusters import MODELS

    warm = jittered_lattice_network(100, 0.5, seed=0)
    rigid_clusters(warm, model=model)
    snap = jittered_lattice_network(n, p, seed=seed)
    c = snap.contacts
    times, cpu_times, game_times = [], [], []
    result = None
    k, l = MODELS[model]
    mult = np.where(c.state == 2, 2, 1) if model == "frictional" else np.ones(len(c), np.int64)
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        result = rigid_clusters(snap, model=model)
        times.append(time.perf_counter() - t0)
        cpu_times.append(time.process_time() - c0)
        t0 = time.perf_counter()
        pebble_game(snap.n_particles, c.i, c.j, mult, k=k, l=l)
        game_times.append(time.perf_counter() - t0)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return dict(n=snap.n_particles, p=p, model=model, contacts=len(c), seconds=statistics.median(times),
                cpu_seconds=statistics.median(cpu_times),
                game_seconds=statistics.median(game_times), runs=repeats, peak_mb=peak_mb,
                redundant=result.n_redundant, clusters=result.n_clusters, m_rig=result.m_rig,
                largest=result.largest_cluster_fraction, wraps=bool(result.wraps.any()))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 1e4 and 1e5 only")
    ap.add_argument("--sizes", type=float, nargs="*", help="particle numbers (default 1e4 1e5 1e6)")
    ap.add_argument("--p", type=float, nargs="*", help=f"non-sliding fractions (default {P_VALUES})")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--model", default="frictional", choices=["frictional", "central"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--case", nargs=2, type=float, help=argparse.SUPPRESS)  # internal: run one case, print JSON
    args = ap.parse_args(argv)
    if args.case:
        print(json.dumps(run_case(int(args.case[0]), args.case[1], args.repeats, args.model, args.seed)))
        return 0
    sizes = [int(s) for s in (args.sizes or ([1e4, 1e5] if args.quick else [1e4, 1e5, 1e6]))]
    ps = args.p or list(P_VALUES)
    print(f"model={args.model}, median of {args.repeats} runs, JIT excluded, one process per case")
    header = f"{'N':>8} {'p':>5} {'contacts':>9} {'seconds':>8} {'cpu s':>7} {'game s':>7} {'peak MB':>8} " \
             f"{'redund.':>8} {'clusters':>8} {'m_rig':>6} {'largest':>7} {'wraps':>5}  target"
    print(header)
    status = 0
    for n in sizes:
        for p in ps:
            cmd = [sys.executable, __file__, "--case", str(n), str(p), "--repeats", str(args.repeats),
                   "--model", args.model, "--seed", str(args.seed)]
            out = subprocess.run(cmd, capture_output=True, text=True)
            if out.returncode:
                print(f"{n:>8} {p:>5} failed:\n{out.stderr}")
                status = 1
                continue
            r = json.loads(out.stdout.strip().splitlines()[-1])
            target = TARGETS.get(n) if args.model == "frictional" else None
            verdict = "" if target is None else ("ok" if r["seconds"] < target else f"MISSED (< {target} s)")
            if n == 1_000_000 and r["peak_mb"] >= 1024 and args.model == "frictional":
                verdict += " MEMORY MISSED (< 1 GB)"
            print(f"{r['n']:>8} {p:>5} {r['contacts']:>9} {r['seconds']:>8.3f} {r['cpu_seconds']:>7.3f} "
                  f"{r['game_seconds']:>7.3f} "
                  f"{r['peak_mb']:>8.0f} {r['redundant']:>8} {r['clusters']:>8} {r['m_rig']:>6.3f} "
                  f"{r['largest']:>7.3f} {str(r['wraps']):>5}  {verdict}", flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
