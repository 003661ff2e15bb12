"""Speed of the 2D LF-DEM engine (contactnet.simulators.lfdem2d).

The issue-5 case: phi = 0.76, bidisperse 1:1.4 (zeta = 0.5), critical-load
model, mu = 1, rate-controlled at rate = 1 (F_CL units, frictional regime),
kn = 20000, kt = kn/2, delta = 1e-3, lubrication cut-off 0.5, max
displacement 2e-3.  CPU time is ``time.process_time`` on one core (BLAS
threads pinned to 1); JIT compilation is excluded (a warm-up run first).

Two tables:

* cost per unit strain at N = 500 and 1000: each run pre-shears the random
  initial state to ``--pre`` (so that the frictional contact network has
  formed), then times the strain window ``--window``; medians over seeds;
* scaling: a fresh process per N and solver (the default Cholesky and, up
  to ``--superlu-up-to``, SciPy's SuperLU), 300 steps from the initial
  state, then the median time of the next 100 steps, the peak resident set
  of the process and the size of the Cholesky factor; a least-squares
  slope of log(time per step) against log N at the end.

Usage: python benchmarks/bench_lfdem2d.py [--quick] [--pre STRAIN] [--window STRAIN]
       [--sizes N ...] [--superlu-up-to N]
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
    """The issue-5 benchmark case (``kw``: extra SimulationConfig fields)."""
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


def child(n, steps, pre_steps, solver, pre_strain=0.0):
    """Run in a fresh process: per-step time after ``pre_steps`` steps (or,
    when ``pre_strain > 0``, after shearing to that strain), and the peak
    RSS, for N particles with the given linear solver."""
    from contactnet.simulators.lfdem2d import Simulation

    t0 = time.process_time()
    sim = Simulation(_config(n, 0, solver=solver, max_steps=None if pre_strain > 0 else pre_steps))
    t_init = time.process_time() - t0
    sim.run(pre_strain if pre_strain > 0 else 10.0, quiet=True)
    engine = sim.engine
    state = sim.state
    per_step = []
    for _ in range(steps):
        t1 = time.process_time()
        engine.step(state, advance=True)
        per_step.append(time.process_time() - t1)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    chol = engine.solver.cholesky
    extra = {} if chol is None else {"flops": chol.flops, "orderings": chol.n_orderings,
                                     "factor_mb": 8e-6 * chol.factor_size}
    print(json.dumps({"n": n, "per_step": float(np.median(per_step)), "rss_mb": rss, "init_s": t_init,
                      "strain": state.strain, **extra}))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--scaling-only", action="store_true", help="skip the cost-per-strain table")
    ap.add_argument("--pre", type=float, default=None, help="pre-shear strain before timing")
    ap.add_argument("--window", type=float, default=None, help="strain window timed")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--steps", type=int, default=100, help=argparse.SUPPRESS)
    ap.add_argument("--pre-steps", type=int, default=300, help=argparse.SUPPRESS)
    ap.add_argument("--solver", default="cholesky", help=argparse.SUPPRESS)
    ap.add_argument("--sizes", type=int, nargs="*", default=None, help="N of the scaling table")
    ap.add_argument("--pre-strain", type=float, default=0.0,
                    help="scaling table: shear to this strain first instead of 300 steps (steady state)")
    ap.add_argument("--superlu-up-to", type=int, default=10000,
                    help="also time SciPy's SuperLU for N up to this (0: never)")
    args = ap.parse_args(argv)
    if args.child is not None:
        child(args.child, args.steps, args.pre_steps, args.solver, args.pre_strain)
        return 0
    pre = args.pre if args.pre is not None else (0.02 if args.quick else 0.3)
    window = args.window if args.window is not None else (0.01 if args.quick else 0.05)
    sizes = (200, 500) if args.quick else (500, 1000)
    measure(64, 0, 0.001, 0.001)  # JIT warm-up
    if not args.scaling_only:
        per_strain_table(args, pre, window, sizes)
    scaling_table(args)
    return 0


def per_strain_table(args, pre, window, sizes):
    """CPU time per unit strain after a pre-shear (medians over seeds)."""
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


def scaling_table(args):
    """Time per step against N, one fresh process per (N, solver)."""
    scale = args.sizes or ((500, 1000, 2000) if args.quick else (1000, 2000, 5000, 10000, 20000))
    steps, pre_steps = (20, 50) if args.quick else (args.steps, args.pre_steps)
    after = f"strain {args.pre_strain:g}" if args.pre_strain > 0 else f"{pre_steps} steps"
    print(f"\n| N | solver | ms/step (median of {steps} steps after {after}) | us/step/particle | "
          "peak RSS MB | factor MB | init s |")
    print("|---|---|---|---|---|---|---|")
    times = {}
    for n in scale:
        for solver in ("cholesky", "superlu"):
            if solver == "superlu" and n > args.superlu_up_to:
                continue
            out = subprocess.run([sys.executable, __file__, "--child", str(n), "--steps", str(steps),
                                  "--pre-steps", str(pre_steps), "--solver", solver,
                                  "--pre-strain", str(args.pre_strain)],
                                 capture_output=True, text=True, check=True)
            r = json.loads(out.stdout.strip().splitlines()[-1])
            times[solver, n] = r["per_step"]
            factor = f"{r['factor_mb']:.0f}" if "factor_mb" in r else "-"
            print(f"| {n} | {solver} | {1e3 * r['per_step']:.1f} | {1e6 * r['per_step'] / n:.1f} | "
                  f"{r['rss_mb']:.0f} | {factor} | {r['init_s']:.1f} |", flush=True)
    for solver in ("cholesky", "superlu"):
        ns = sorted(n for s_, n in times if s_ == solver)
        if len(ns) >= 2:
            slope = np.polyfit(np.log(ns), np.log([times[solver, n] for n in ns]), 1)[0]
            print(f"# {solver}: cost per step ~ N^{slope:.2f} over N = {ns[0]}..{ns[-1]} (least squares in log-log)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
