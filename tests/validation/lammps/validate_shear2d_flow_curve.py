"""Validation (not CI): flow curves sigma(rate) of inertial frictional disks and the S-shape at fixed phi.

Grob, Heussinger and Zippelius (Phys. Rev. E 89, 050201(R), 2014) find for
frictional disks (k_n = k_t = 1, zeta_n = zeta_t = 1, mu = 2) under
Lees-Edwards shear at fixed area fraction: Bagnold scaling sigma ~ rate^2 at
low phi, and above a critical phi_c a flow curve that is S-shaped in
rate(sigma) (the stress decreases with the rate over a range of rates:
rate(sigma) = a sigma^(1/2) - b sigma + c sigma^2 with b > 0).

This script runs ``shear2d_inertial`` rate-controlled over a grid of phi and
rates (each point for the same strain), fits the granular model of
:mod:`contactnet.rheology` to each phi, and draws the flow curves::

    nice -n 19 .venv/bin/python tests/validation/lammps/validate_shear2d_flow_curve.py \\
        --outdir /path/to/runs --phi 0.78 0.80 0.82 --rates 1e-3 3e-3 1e-2 3e-2 1e-1 --strain 3 --n 400

Stress control instead (``--stresses``), with independent starts averaged
per target (``--repeats``) and the rate each run starts from
(``--initial-rate``)::

    nice -n 19 .venv/bin/python tests/validation/lammps/validate_shear2d_flow_curve.py \\
        --outdir /path/to/runs --phi 0.786 --stresses 6e-4 1e-3 2e-3 --repeats 4 --steps 200000

Re-running reuses finished points.  Results: ``tests/validation/lammps/README.md``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from contactnet.workflows import Executor
from contactnet.workflows.lammps_runs import LammpsRunSpec, lammps_sweep

HERE = Path(__file__).resolve().parent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", default="validation_flow", type=Path)
    ap.add_argument("--phi", type=float, nargs="+", default=[0.78, 0.80, 0.82])
    ap.add_argument("--rates", type=float, nargs="+", default=[1e-3, 3e-3, 1e-2, 3e-2, 1e-1])
    ap.add_argument("--strain", type=float, default=3.0)
    ap.add_argument("--n", type=int, default=400)
    ap.add_argument("--mu", type=float, default=2.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--figure", type=Path, default=HERE / "figures" / "shear2d_flow_curves.png")
    ap.add_argument("--stresses", type=float, nargs="+", default=None,
                    help="stress control instead: target shear stresses (each run --steps steps)")
    ap.add_argument("--steps", type=int, default=200000)
    ap.add_argument("--initial-rate", type=float, default=None,
                    help="stress control: the rate each run starts from (the scene's default: 1e-3)")
    ap.add_argument("--repeats", type=int, default=1,
                    help="independent starts (seeds 0, 1, ...) per point, averaged per rate or target")
    args = ap.parse_args(argv)
    if args.stresses:
        return stress_controlled(args)
    base = LammpsRunSpec("shear2d_inertial", {"n_particles": args.n, "mu": args.mu, "frame_every": 0,
                                              "checkpoint_every": 0}, None)
    table = lammps_sweep(base, {"phi": args.phi, "rate": args.rates}, args.outdir, strain=args.strain,
                         repeats=args.repeats, executor=Executor(workers=args.workers), name="flow_curve")
    cols = table.columns
    summary = {}
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for phi in sorted(set(cols["phi"].tolist())):
        sel = cols["phi"] == phi
        rate = np.unique(cols["rate"][sel])                     # means over the starts of each rate
        at = [sel & (cols["rate"] == r) for r in rate]
        sigma = np.array([cols["shear_stress"][m].mean() for m in at])
        press = np.array([cols["pressure"][m].mean() for m in at])
        sigma_sem = np.array([cols["shear_stress"][m].std(ddof=1) / np.sqrt(m.sum()) if m.sum() > 1 else np.nan
                              for m in at])
        decreasing = bool(np.any(np.diff(sigma) < 0))
        summary[f"phi={phi:g}"] = {"rate": rate.tolist(), "shear_stress": sigma.tolist(), "pressure": press.tolist(),
                                   "shear_stress_sem": sigma_sem.tolist(), "starts": int(args.repeats),
                                   "mu_eff": (sigma / press).tolist(), "stress_decreases_with_rate": decreasing}
        axes[0].loglog(rate, sigma, "o-", label=f"phi = {phi:g}")
        axes[1].loglog(sigma, rate, "o-", label=f"phi = {phi:g}")
    r = np.array(sorted(set(cols["rate"].tolist())))
    axes[0].loglog(r, np.nanmax(cols["shear_stress"]) * (r / r.max()) ** 2, "k:", lw=1, label="~ rate^2 (Bagnold)")
    axes[0].set_xlabel("rate (sqrt(k_n/m))")
    axes[0].set_ylabel("shear stress (k_n)")
    axes[1].set_xlabel("shear stress (k_n)")
    axes[1].set_ylabel("rate")
    axes[0].legend(fontsize=7)
    axes[1].set_title("rate(sigma): S-shaped where not monotonic")
    fig.suptitle(f"shear2d_inertial, N = {args.n}, mu = {args.mu}, strain {args.strain} per point")
    fig.tight_layout()
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    args.figure.with_suffix(".json").write_text(json.dumps(summary, indent=1))
    print(json.dumps(summary, indent=1))


def fit_granular_model(sigma, rate):
    """Least-squares ``rate = a sigma^(1/2) - b sigma + c sigma^2`` (linear in a, b, c)."""
    from contactnet.rheology import GranularFlowCurve

    A = np.column_stack([np.sqrt(sigma), -sigma, sigma ** 2])
    (a, b, c), *_ = np.linalg.lstsq(A / rate[:, None], np.ones_like(rate), rcond=None)   # relative residuals
    return a, b, c, GranularFlowCurve(max(a, 1e-300), max(b, 0.0), max(c, 1e-300))


def per_target(target, sigma, rate, rate_min=1.5e-7):
    """Means over the starts of each target stress, over the starts that flowed (rate above the controller's floor).

    Returns the sorted targets, the mean stress and mean rate of the flowing
    starts (the jammed value where none flowed), the number of flowing starts
    and the standard error of the mean rate (NaN with fewer than two).
    """
    out = []
    for t in np.unique(target):
        at = target == t
        flow = at & (rate > rate_min)
        use = flow if flow.any() else at
        n = int(flow.sum())
        sem = float(np.std(rate[use], ddof=1) / np.sqrt(n)) if n >= 2 else float("nan")
        out.append((t, float(np.mean(sigma[use])), float(np.mean(rate[use])), n, sem))
    t, s, r, n, e = (np.array(c) for c in zip(*out))
    return t, s, r, n.astype(int), e


def stress_controlled(args):
    """rate(sigma) from stress-controlled runs (mean rate over the second half of each run) and the model fit."""
    params = {"n_particles": args.n, "mu": args.mu, "frame_every": 0, "checkpoint_every": 0}
    if args.initial_rate is not None:
        params["initial_rate"] = args.initial_rate
    base = LammpsRunSpec("shear2d_inertial", params, args.steps)
    table = lammps_sweep(base, {"phi": args.phi, "stress": args.stresses}, args.outdir, repeats=args.repeats,
                         executor=Executor(workers=args.workers), name="stress_controlled")
    cols = table.columns
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = {}
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for phi in sorted(set(cols["phi"].tolist())):
        sel = cols["phi"] == phi
        target, sigma, rate, n_flow, rate_sem = per_target(cols["stress"][sel], cols["shear_stress"][sel],
                                                            cols["rate"][sel])
        entry = {"target": target.tolist(), "shear_stress": sigma.tolist(), "rate": rate.tolist(),
                 "rate_sem": rate_sem.tolist(), "flowing_starts": n_flow.tolist(),
                 "starts": int(args.repeats), "rate_decreases_with_stress": bool(np.any(np.diff(rate) < 0))}
        jammed = n_flow == 0                         # every start pinned at the controller's rate_min
        ok = ~jammed
        entry["jammed_targets"] = target[jammed].tolist()
        (points,) = ax.loglog(sigma[ok], rate[ok], "o", label=f"phi = {phi:g}")
        if jammed.any():
            ax.loglog(sigma[jammed], rate[jammed], "v", color=points.get_color(), mfc="none",
                      label=f"phi = {phi:g}: jammed (rate at rate_min)")
        if ok.sum() >= 5:
            a, b, c, model = fit_granular_model(sigma[ok], rate[ok])
            if min(a, b, c) > 0:
                crit = model.critical_point
                entry.update(a=a, b=b, c=c, model_monotonic=bool(model.is_monotonic), a_critical=crit.a_c,
                             sigma_critical=crit.sigma_c)
                grid = np.geomspace(sigma[ok].min(), sigma[ok].max(), 200)
                ax.loglog(grid, model.rate(grid), "-", lw=0.8, color=points.get_color())
        summary[f"phi={phi:g}"] = entry
    ax.set_xlabel("shear stress (k_n)")
    ax.set_ylabel("mean rate (sqrt(k_n/m))")
    ax.set_title("stress control: rate(sigma), lines: a s^1/2 - b s + c s^2")
    ax.legend(fontsize=7)
    fig.tight_layout()
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    args.figure.with_suffix(".json").write_text(json.dumps(summary, indent=1))
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
