"""SnapshotStore throughput: append (with its per-frame commit), lazy read, file size.

Usage: python benchmarks/bench_store.py [--quick]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time

import numpy as np

import contactnet as cn
from contactnet.generators import triangular_lattice
from contactnet.io import SnapshotStore


def frame(n_side: int, seed: int) -> cn.Snapshot:
    pos, box, i, j = triangular_lattice(n_side, n_side + n_side % 2, 0.5, 0.02, seed=seed)
    n = len(pos)
    rng = np.random.default_rng(seed)
    c = cn.Contacts(i, j, state=rng.integers(0, 4, len(i)), normal_force=rng.random(len(i)),
                    tangential_force=rng.normal(size=(len(i), 2)))
    return cn.Snapshot(pos, np.full(n, 0.5), box, contacts=c, velocities=rng.normal(size=(n, 2)),
                       angular_velocities=rng.normal(size=n), stresslets={"contact": rng.normal(size=(n, 2, 2))},
                       time=float(seed), strain=0.01 * seed)


def run(n_side: int, n_frames: int, repeats: int):
    snaps = [frame(n_side, k) for k in range(n_frames)]
    n, nc = snaps[0].n_particles, len(snaps[0].contacts)
    app, cpu, rd, sizes = [], [], [], []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "b.h5")
            t0, c0 = time.perf_counter(), time.process_time()
            with SnapshotStore(path, "w") as store:
                for s in snaps:
                    store.append(s)
            app.append((time.perf_counter() - t0) / n_frames)
            cpu.append((time.process_time() - c0) / n_frames)
            sizes.append(os.path.getsize(path))
            with SnapshotStore(path) as store:
                t0 = time.perf_counter()
                for k in range(n_frames):
                    store[k]
                rd.append((time.perf_counter() - t0) / n_frames)
    raw = sum(s.positions.nbytes + s.radii.nbytes + s.velocities.nbytes + s.angular_velocities.nbytes
              + s.stresslets["contact"].nbytes + 8 * 2 * nc + 8 * nc * 4 for s in snaps[:1]) * n_frames
    print(f"| {n:>7} | {nc:>7} | {n_frames:>4} | {1e3 * statistics.median(app):8.2f} | "
          f"{1e3 * statistics.median(cpu):8.2f} | "
          f"{1e3 * statistics.median(rd):8.2f} | {statistics.median(sizes) / 1e6:7.2f} | {raw / 1e6:7.2f} |")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    cases = [(32, 50)] if args.quick else [(32, 100), (100, 50), (316, 10)]
    print("| N | N_c | frames | append ms/frame (wall) | append ms/frame (CPU) | read ms/frame | file MB | raw MB |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for n_side, n_frames in cases:
        run(n_side, n_frames, 3)
    return 0


if __name__ == "__main__":
    sys.exit(main())
