"""Cholesky (the default) vs SuperLU vs AMG-preconditioned CG for the 2D LF-DEM resistance solve.

The issue-5 benchmark case (benchmarks/bench_lfdem2d.py: phi = 0.76,
bidisperse 1:1.4, critical load, mu = 1, rate = 1, kn = 20000, delta = 1e-3).
For each N the random initial state is pre-sheared by ``--pre`` steps
with SuperLU (MMD on A^T + A, symmetric mode), so that the frictional
contact network has formed.  From that state, the same ``--steps`` steps
are then run once with each solver (the engine's supernodal Cholesky on a
METIS order, SuperLU, and AMG-CG when pyamg is installed), and the script
records

* CPU ms per full engine step and ms spent in the solver (assembly +
  factorisation or AMG set-up + the three right-hand sides), medians over
  the steps;
* the largest relative residual ``||A x - b||_2 / ||b||_2`` over all steps
  and right-hand sides, for each solver;
* the largest particle-position difference between each trajectory and
  SuperLU's after the last step (minimum image, units of the small radius);
* the mean CG iteration count per non-zero right-hand side.

The AMG solver (pyamg smoothed aggregation on the 3x3-block matrix, near
null space = the three unit dof vectors per particle, symmetric block
Gauss-Seidel smoothing, CG to ``||r|| <= rtol ||b||`` (``--rtol``,
default 1e-11), warm start from the previous step's solution of the same
right-hand side, the hierarchy rebuilt every ``--rebuild`` steps and used
as preconditioner of CG on the current matrix in between) falls back to
SuperLU when CG has not converged in ``--maxiter`` iterations.

CPU time is ``time.process_time`` on one core (BLAS threads pinned to 1).
AMG needs pyamg (``pip install pyamg``); without it (or with
``--no-amg``) only the direct solvers are compared.

Measured figures and their discussion: benchmarks/README.md, section
"Solver comparison" (Cholesky 2.5-5x faster than SuperLU at equal accuracy;
AMG-CG linear in N but 20-30x slower up to N = 10^4, ~35-40 CG iterations
per right-hand side).

Usage: python benchmarks/bench_lfdem2d_solver.py [--quick] [--sizes 1000 2000 ...]
       [--pre STEPS] [--steps STEPS] [--rebuild K] [--no-amg]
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


class TimedDirect:
    """The engine's ResistanceSolver (``method``: "cholesky" or "superlu"),
    with its time and residuals recorded."""

    def __init__(self, n, method="cholesky"):
        from contactnet.simulators.lfdem2d.solver import ResistanceSolver

        self._inner = ResistanceSolver(n, method=method)
        self.seconds = []
        self.residuals = []
        self.iterations = []

    @property
    def matrix(self):
        return self._inner.matrix

    def factorize(self, i, j, blocks, radii, positions=None):
        t0 = time.process_time()
        self._inner.factorize(i, j, blocks, radii, positions)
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

    def factorize(self, i, j, blocks, radii, positions=None):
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
            direct = ResistanceSolver(self.n, method="superlu")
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


def compare(n, pre, steps, rebuild, maxiter, rtol, amg=True):
    from contactnet.simulators.lfdem2d import Simulation

    sim = Simulation(_config(n, 0, solver="superlu", max_steps=pre))
    sim.run(10.0, quiet=True)
    engine = sim.engine
    state0 = sim.state.copy()
    solvers = {"superlu": TimedDirect(n, "superlu"), "cholesky": TimedDirect(n, "cholesky")}
    if amg:
        solvers["amg"] = AMGSolver(n, rtol=rtol, maxiter=maxiter, rebuild=rebuild)
    out = dict(n=n, strain0=state0.strain)
    finals = {}
    for name, solver in solvers.items():
        st, t = _run(engine, state0, solver, steps)
        finals[name] = st
        out[name + "_step"] = np.median(t)
        out[name + "_solver"] = np.median(solver.seconds)
        out[name + "_res"] = max(solver.residuals)
    for name in solvers:
        d = finals[name].positions - finals["superlu"].positions
        d[:, 0] -= engine.lx * np.round(d[:, 0] / engine.lx)
        d[:, 1] -= engine.ly * np.round(d[:, 1] / engine.ly)
        out[name + "_dpos"] = float(np.abs(d).max())
    if amg:
        out["its"] = float(np.mean(solvers["amg"].iterations))
        out["fallbacks"] = solvers["amg"].fallbacks
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument("--pre", type=int, default=None, help="pre-shear steps (direct solver)")
    ap.add_argument("--steps", type=int, default=None, help="steps compared")
    ap.add_argument("--rebuild", type=int, default=1, help="rebuild the AMG hierarchy every K steps")
    ap.add_argument("--maxiter", type=int, default=300)
    ap.add_argument("--rtol", type=float, default=1e-11)
    ap.add_argument("--no-amg", action="store_true", help="skip the (slow) AMG solver")
    args = ap.parse_args(argv)
    sizes = args.sizes or ((500, 1000) if args.quick else (1000, 2000, 5000, 10000))
    pre = args.pre if args.pre is not None else (100 if args.quick else 600)
    steps = args.steps if args.steps is not None else (20 if args.quick else 200)
    try:
        import pyamg  # noqa: F401
        amg = not args.no_amg
    except ImportError:
        amg = False
    compare(64, 2, 2, 1, args.maxiter, args.rtol, amg)  # JIT warm-up
    print(f"# lfdem2d resistance solve: Cholesky (default) vs SuperLU vs SA-AMG + CG (rtol {args.rtol:g}, "
          f"rebuild every {args.rebuild}, warm start); pre-shear {pre} steps, {steps} steps compared; one core")
    names = ["cholesky", "superlu"] + (["amg"] if amg else [])
    print("| N | strain0 | " + " | ".join(f"ms/step {x}" for x in names) + " | "
          + " | ".join(f"solver ms {x}" for x in names) + " | CG its/rhs | max relres | max |dx| vs SuperLU |")
    print("|" + "---|" * (2 + 2 * len(names) + 3))
    for n in sizes:
        r = compare(n, pre, steps, args.rebuild, args.maxiter, args.rtol, amg)
        cells = [f"{1e3 * r[x + '_step']:.1f}" for x in names] + [f"{1e3 * r[x + '_solver']:.1f}" for x in names]
        res = " / ".join(f"{r[x + '_res']:.0e}" for x in names)
        dx = " / ".join(f"{r[x + '_dpos']:.0e}" for x in names if x != "superlu")
        its = f"{r['its']:.0f}" if amg else "-"
        print(f"| {n} | {r['strain0']:.3f} | " + " | ".join(cells) + f" | {its} | {res} | {dx} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
