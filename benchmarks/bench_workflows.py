"""Batch analysis at scale: wall time and peak memory of ``analyze_inputs`` over many files.

The claim checked here (issue 7): a run over many files needs no more memory
per worker than one file, because each task reads one frame at a time of the
one file it is given and returns only rows.  For K = few and K = many input
stores of N-particle frames, each case runs in a fresh process and reports

- the driver's peak RSS (``ru_maxrss`` of the case process),
- the largest worker's peak RSS (``ru_maxrss`` of its children),

beside the peak of a serial run over a single file.  Worker peaks should not
grow with K.

Usage::

    python benchmarks/bench_workflows.py            # N = 1e5, K = 2 and 16 files, 2 workers
    python benchmarks/bench_workflows.py --quick    # N = 1e4, K = 2 and 8
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def _write_files(folder, k_files, n, frames):
    from contactnet import Contacts
    from contactnet.generators import jittered_lattice_network
    from contactnet.io import SnapshotStore

    paths = []
    for k in range(k_files):
        path = os.path.join(folder, f"run{k:05d}.h5")
        if not os.path.exists(path):
            with SnapshotStore(path, "w") as store:
                for f in range(frames):
                    snap = jittered_lattice_network(n, 0.5, seed=1000 * k + f)
                    c = snap.contacts
                    fn = np.random.default_rng(f).uniform(0.5, 1.5, len(c))
                    store.append(snap.with_contacts(Contacts(c.i, c.j, state=c.state, normal_force=fn,
                                                             branch=c.branch)).replace(strain=0.1 * f))
        paths.append(path)
    return paths


def _case(args):
    from contactnet.workflows import Executor, analyze_inputs, expand_inputs

    paths = [os.path.join(args.folder, f"run{k:05d}.h5") for k in range(args.files)]
    specs = expand_inputs(paths)
    t0 = time.perf_counter()
    result = analyze_inputs(specs, executor=Executor(workers=args.workers))
    wall = time.perf_counter() - t0
    me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(json.dumps({"wall": wall, "driver_mb": me, "worker_mb": kids, "rows": int(result.summary["n_frames"])}))


def _run_case(folder, files, workers):
    out = subprocess.run([sys.executable, __file__, "--case", "--folder", folder, "--files", str(files),
                          "--workers", str(workers)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--case", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--folder", help=argparse.SUPPRESS)
    p.add_argument("--files", type=int, help=argparse.SUPPRESS)
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args(argv)
    if args.case:
        _case(args)
        return 0
    n, frames, many = (10_000, 2, 8) if args.quick else (100_000, 2, 16)
    with tempfile.TemporaryDirectory() as folder:
        _write_files(folder, many, n, frames)
        _run_case(folder, 1, 1)                     # warm the numba cache
        print(f"N = {n} particles per frame, {frames} frames per file, {os.cpu_count()} cores")
        print(f"{'files':>6} {'workers':>7} {'wall s':>8} {'driver MB':>10} {'worker MB':>10} {'rows':>5}")
        for files, workers in ((1, 1), (2, args.workers), (many, args.workers)):
            runs = [_run_case(folder, files, workers) for _ in range(args.repeats)]
            med = {k: statistics.median(r[k] for r in runs) for k in ("wall", "driver_mb", "worker_mb")}
            worker = f"{med['worker_mb']:10.0f}" if workers > 1 else f"{'-':>10}"
            print(f"{files:6d} {workers:7d} {med['wall']:8.2f} {med['driver_mb']:10.0f} {worker} "
                  f"{runs[0]['rows']:5d}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
