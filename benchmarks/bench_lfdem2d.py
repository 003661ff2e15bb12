"""Speed of the 2D LF-DEM engine (contactnet.simulators.lfdem2d).

The issue-5 case: phi = 0.76, bidisperse 1:1.4 (zeta = 0.5), critical-load
model, mu = 1, rate-controlled at rate = 1 (F_CL units, frictional regime),
kn = 20000, kt = kn/2, delta = 1e-3, lubrication cut-off 0.5, max
displacement 2e-3.  Each run pre-shears the random initial state (so that
the frictional contact network has formed), then measures CPU time
(``time.process_time``, one core: BLAS threads pinned to 1) per step and
per unit strain over a strain window.  Medians over seeds.  JIT compilation
is excluded (a warm-up run first).  Peak memory: resident-set high-water
mark of a fresh process running only that N.

Usage: python benchmarks/bench_lfdem2d.py [--quick] [--pre STRAIN] [--window STRAIN]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402


class _Stop(Exception):
    """Raised by a step callback to end a timed window."""


def _config(n, seed, **kw):
    from contactnet.simulators.lfdem2d import SimulationConfig

    return SimulationConfig(n, 0.76, size_ratio=1.4, small_area_fraction=0.5, mu=1.0, rate=1.0,
                            repulsion="critical_load", kn=20000.0, delta=1e-3, lubrication_cutoff=0.5,
                            max_displacement=2e-3, seed=seed, **kw)


def measure(n, seed, pre, window, max_steps=None):
    """(cpu seconds per step, steps per strain, cpu seconds per strain, Z_f) after a pre-shear."""
    from contactnet.simulators.lfdem2d import Simulation

    sim = Simulation(_config(n, seed))
    if pre > 0:
        sim.run(pre, quiet=True)
    steps = []
    zf = []
    t0 = time.process_time()
    strain0 = sim.state.strain
    cfg_steps = max_steps

    def cb(st, d):
        steps.append(1)
        zf.append(2.0 * np.count_nonzero((d.state == 1) | (d.state == 2)) / n)
        if cfg_steps is not None and len(steps) >= cfg_steps:
            raise _Stop

    try:
        sim.run(strain0 + window, quiet=True, step_callback=cb)
    except _Stop:
        pass
    cpu = time.process_time() - t0
    dstrain = sim.state.strain - strain0
    k = len(steps)
    return cpu / k, k / dstrain, cpu / dstrain, float(np.mean(zf))


def child(n, steps):
    """Run in a fresh process: per-step time and peak RSS for N particles."""
    from contactnet.simulators.lfdem2d import Simulation

    t0 = time.process_time()
    sim = Simulation(_config(n, 0))
    t_init = time.process_time() - t0
    sim.run(0.002, quiet=True)            # a few steps so that contacts exist
    per_step, _, _, zf = measure_existing(sim, steps)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps({"n": n, "per_step": per_step, "rss_mb": rss, "init_s": t_init, "zf": zf}))


def measure_existing(sim, steps):
    count = []
    t0 = time.process_time()

    def cb(st, d):
        count.append(1)
        if len(count) >= steps:
            raise _Stop

    try:
        sim.run(sim.state.strain + 10.0, quiet=True, step_callback=cb)
    except _Stop:
        pass
    cpu = time.process_time() - t0
    return cpu / len(count), None, None, 0.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--pre", type=float, default=None, help="pre-shear strain before timing")
    ap.add_argument("--window", type=float, default=None, help="strain window timed")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--steps", type=int, default=20, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child is not None:
        child(args.child, args.steps)
        return 0
    pre = args.pre if args.pre is not None else (0.02 if args.quick else 0.3)
    window = args.window if args.window is not None else (0.01 if args.quick else 0.05)
    sizes = (200, 500) if args.quick else (500, 1000)
    measure(64, 0, 0.001, 0.001)  # JIT warm-up
    print(f"# lfdem2d, phi=0.76, 1:1.4, critical load, mu=1, rate=1, kn=2e4; pre-shear {pre}, window {window}; "
          f"medians of {args.seeds} seeds; one core")
    print("| N | ms/step | steps/strain | CPU s/strain | Z_f | LF-DEM ref s/strain |")
    print("|---|---|---|---|---|---|")
    ref = {500: "~97", 1000: "~270"}
    for n in sizes:
        rows = [measure(n, seed, pre, window) for seed in range(args.seeds)]
        med = np.median(np.array(rows), axis=0)
        print(f"| {n} | {1e3 * med[0]:.1f} | {med[1]:.0f} | {med[2]:.1f} | {med[3]:.2f} | {ref.get(n, '')} |",
              flush=True)
    scale = (500, 1000, 2000) if args.quick else (1000, 2000, 5000, 10000)
    print("\n| N | ms/step (fresh process, 20 steps) | ms/step/N (us) | peak RSS MB | init s |")
    print("|---|---|---|---|---|")
    for n in scale:
        out = subprocess.run([sys.executable, __file__, "--child", str(n), "--steps", str(args.steps)],
                             capture_output=True, text=True, check=True)
        r = json.loads(out.stdout.strip().splitlines()[-1])
        print(f"| {n} | {1e3 * r['per_step']:.1f} | {1e6 * r['per_step'] / n:.1f} | {r['rss_mb']:.0f} | "
              f"{r['init_s']:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
