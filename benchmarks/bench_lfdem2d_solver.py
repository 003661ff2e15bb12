"""Direct (SuperLU) versus AMG-preconditioned CG for the 2D LF-DEM resistance solve.

The issue-5 benchmark case (benchmarks/bench_lfdem2d.py: phi = 0.76,
bidisperse 1:1.4, critical load, mu = 1, rate = 1, kn = 20000, delta = 1e-3).
For each N the random initial state is pre-sheared by ``--pre`` steps with
the engine's own solver (``ResistanceSolver``: SuperLU, MMD on A^T + A,
symmetric mode), so that the frictional contact network has formed.  From
that state, the same ``--steps`` steps are then run twice, once with each
solver, and the script records

* CPU ms per full engine step and ms spent in the solver (assembly +
  factorisation or AMG set-up + the three right-hand sides), medians over
  the steps;
* the largest relative residual ``||A x - b||_2 / ||b||_2`` over all steps
  and right-hand sides, for both solvers;
* the largest particle-position difference between the two trajectories
  after the last step (minimum image, units of the small radius);
* the mean CG iteration count per non-zero right-hand side.

The AMG solver (pyamg smoothed aggregation on the 3x3-block matrix, near
null space = the three unit dof vectors per particle, symmetric block
Gauss-Seidel smoothing, CG to ``||r|| <= rtol ||b||`` (``--rtol``,
default 1e-11), warm start from the previous step's solution of the same
right-hand side, the hierarchy rebuilt every ``--rebuild`` steps and used
as preconditioner of CG on the current matrix in between) falls back to
SuperLU when CG has not converged in ``--maxiter`` iterations.

CPU time is ``time.process_time`` on one core (BLAS threads pinned to 1).
Needs pyamg (``pip install pyamg``).

Measured (2026-12-12, 2-core VM shared with other jobs, load ~5, one run
per N; medians over the compared steps: 200 at N <= 2000, 50 above;
pre-shear 600 steps, strain ~0.08-0.11; pyamg 5.4.1, scipy 1.17.1):

| N | ms/step direct | ms/step AMG | CG its/rhs | max relres AMG | max dx |
|---|---|---|---|---|---|
| 1000 | 16.3 | 169.9 | 35 | 1.0e-11 | 1.1e-11 |
| 2000 | 29.8 | 421.4 | 37 | 1.0e-11 | 4.5e-11 |
| 5000 | 91.2 | 576.0 | 38 | 1.0e-11 | 1.3e-11 |
| 10000 | 279.4 | 1178.6 | 37 | 1.0e-11 | 3.0e-11 |

AMG + CG is accurate (no fallbacks) and its cost is ~linear in N, but it
is 4-10x slower than SuperLU up to N = 10^4, so the engine keeps the direct
solver.  The iteration count stays at ~35-40 per right-hand side whatever
the variant (rigid-body near null space, energy-minimising or root-node
prolongation, evolution strength, W-cycles, Ruge-Stuben): the stiff squeeze
lubrication 1/(h + delta) constrains only normal relative motion, so the
near null space holds the floppy modes of the near-contact network, which
local aggregates do not represent.

Usage: python benchmarks/bench_lfdem2d_solver.py [--quick] [--sizes 1000 2000 ...]
       [--pre STEPS] [--steps STEPS] [--rebuild K]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_lfdem2d import _config  # noqa: E402


class _Stop(Exception):
    """Ends a pre-shear run after a given number of steps."""


class TimedDirect:
    """The engine's ResistanceSolver, with its time and residuals recorded."""

    def __init__(self, n):
        from contactnet.simulators.lfdem2d.solver import ResistanceSolver

        self._inner = ResistanceSolver(n)
        self.seconds = []
        self.residuals = []
        self.iterations = []

    @property
    def matrix(self):
        return self._inner.matrix

    def factorize(self, i, j, blocks, radii):
        t0 = time.process_time()
        self._inner.factorize(i, j, blocks, radii)
        self._t = time.process_time() - t0

    def solve(self, rhs):
        t0 = time.process_time()
        x = self._inner.solve(rhs)
        self.seconds.append(self._t + time.process_time() - t0)
        self.residuals.append(_relres(self.matrix, x, rhs))
        return x


class AMGSolver:
    """Smoothed-aggregation AMG + CG with warm start and hierarchy reuse."""

    def __init__(self, n, rtol=1e-11, maxiter=300, rebuild=1):
        from contactnet.errors import require

        self.pyamg = require("pyamg", "the AMG resistance solver", "amg")
        self.n = int(n)
        self.rtol = float(rtol)
        self.maxiter = int(maxiter)
        self.rebuild = int(rebuild)
        self.matrix = None
        self._ml = None
        self._age = 0
        self._prev = None
        self._blocks = None
        self.seconds = []
        self.residuals = []
        self.iterations = []
        self.fallbacks = 0
        near_null = np.zeros((3 * self.n, 3))
        for c in range(3):
            near_null[c::3, c] = 1.0
        self._near_null = near_null

    def factorize(self, i, j, blocks, radii):
        from contactnet.simulators.lfdem2d import _kernels

        t0 = time.process_time()
        data, indices, indptr = _kernels.assemble_csr(self.n, i, j, blocks, radii)
        size = 3 * self.n
        self.matrix = sp.csr_matrix((data, indices, indptr), shape=(size, size))
        self._args = (i, j, blocks, radii)
        if self._ml is None or self._age >= self.rebuild:
            smoother = ("block_gauss_seidel", {"sweep": "symmetric", "iterations": 2})
            self._ml = self.pyamg.smoothed_aggregation_solver(
                self.matrix.tobsr(blocksize=(3, 3)), B=self._near_null, max_coarse=300,
                presmoother=smoother, postsmoother=smoother)
            self._precond = self._ml.aspreconditioner(cycle="V")
            self._age = 0
        self._age += 1
        self._t = time.process_time() - t0

    def solve(self, rhs):
        t0 = time.process_time()
        rhs = np.asarray(rhs, dtype=np.float64)
        cols = rhs.reshape(rhs.shape[0], -1)
        out = np.zeros_like(cols)
        failed = False
        for c in range(cols.shape[1]):
            b = cols[:, c]
            bnorm = np.linalg.norm(b)
            if bnorm == 0.0:
                continue
            x0 = None if self._prev is None else self._prev[:, c]
            count = [0]

            def cb(_xk, count=count):
                count[0] += 1

            x, info = spla.cg(self.matrix, b, x0=x0, rtol=self.rtol, atol=0.0, maxiter=self.maxiter,
                              M=self._precond, callback=cb)
            self.iterations.append(count[0])
            if info != 0 or np.linalg.norm(self.matrix @ x - b) > 10 * self.rtol * bnorm:
                failed = True
                break
            out[:, c] = x
        if failed:   # bounded iteration count exceeded: direct solve of this step
            from contactnet.simulators.lfdem2d.solver import ResistanceSolver

            self.fallbacks += 1
            direct = ResistanceSolver(self.n)
            direct.factorize(*self._args)
            out = direct.solve(cols)
        self._prev = out.copy()
        self.seconds.append(self._t + time.process_time() - t0)
        self.residuals.append(_relres(self.matrix, out, cols))
        return out.reshape(rhs.shape)


def _relres(a, x, b):
    x = x.reshape(x.shape[0], -1)
    b = b.reshape(b.shape[0], -1)
    worst = 0.0
    for c in range(b.shape[1]):
        nb = np.linalg.norm(b[:, c])
        if nb > 0:
            worst = max(worst, float(np.linalg.norm(a @ x[:, c] - b[:, c]) / nb))
    return worst


def _run(engine, state, solver, steps):
    engine.solver = solver
    st = state.copy()
    per_step = []
    for _ in range(steps):
        t0 = time.process_time()
        engine.step(st, advance=True)
        per_step.append(time.process_time() - t0)
    return st, per_step


def compare(n, pre, steps, rebuild, maxiter, rtol):
    from contactnet.simulators.lfdem2d import Simulation

    sim = Simulation(_config(n, 0))
    count = [0]

    def cb(_st, _d):
        count[0] += 1
        if count[0] >= pre:
            raise _Stop

    try:
        sim.run(10.0, quiet=True, step_callback=cb)
    except _Stop:
        pass
    engine = sim.engine
    state0 = sim.state.copy()
    direct = TimedDirect(n)
    amg = AMGSolver(n, rtol=rtol, maxiter=maxiter, rebuild=rebuild)
    st_d, t_d = _run(engine, state0, direct, steps)
    st_a, t_a = _run(engine, state0, amg, steps)
    d = st_a.positions - st_d.positions
    d[:, 0] -= engine.lx * np.round(d[:, 0] / engine.lx)
    d[:, 1] -= engine.ly * np.round(d[:, 1] / engine.ly)
    return dict(n=n, strain0=state0.strain, direct_step=np.median(t_d), amg_step=np.median(t_a),
                direct_solver=np.median(direct.seconds), amg_solver=np.median(amg.seconds),
                direct_res=max(direct.residuals), amg_res=max(amg.residuals),
                its=float(np.mean(amg.iterations)), fallbacks=amg.fallbacks,
                dpos=float(np.abs(d).max()))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument("--pre", type=int, default=None, help="pre-shear steps (direct solver)")
    ap.add_argument("--steps", type=int, default=None, help="steps compared")
    ap.add_argument("--rebuild", type=int, default=1, help="rebuild the AMG hierarchy every K steps")
    ap.add_argument("--maxiter", type=int, default=300)
    ap.add_argument("--rtol", type=float, default=1e-11)
    args = ap.parse_args(argv)
    sizes = args.sizes or ((500, 1000) if args.quick else (1000, 2000, 5000, 10000))
    pre = args.pre if args.pre is not None else (100 if args.quick else 600)
    steps = args.steps if args.steps is not None else (20 if args.quick else 200)
    compare(64, 2, 2, 1, args.maxiter, args.rtol)  # JIT warm-up
    print(f"# lfdem2d resistance solve: SuperLU vs SA-AMG + CG (rtol {args.rtol:g}, rebuild every "
          f"{args.rebuild}, warm start); pre-shear {pre} steps, {steps} steps compared; one core")
    print("| N | strain0 | ms/step direct | ms/step AMG | solver ms direct | solver ms AMG | CG its/rhs "
          "| fallbacks | max relres direct | max relres AMG | max |dx| after steps |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for n in sizes:
        r = compare(n, pre, steps, args.rebuild, args.maxiter, args.rtol)
        print(f"| {n} | {r['strain0']:.3f} | {1e3 * r['direct_step']:.1f} | {1e3 * r['amg_step']:.1f} | "
              f"{1e3 * r['direct_solver']:.1f} | {1e3 * r['amg_solver']:.1f} | {r['its']:.0f} | {r['fallbacks']} | "
              f"{r['direct_res']:.1e} | {r['amg_res']:.1e} | {r['dpos']:.1e} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
