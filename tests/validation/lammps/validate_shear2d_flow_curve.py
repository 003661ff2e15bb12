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

The strain each stress-controlled start flowed before it jammed (the
metastable region of transient flow), from the stores of finished runs,
without running anything (``--lifetimes``)::

    .venv/bin/python tests/validation/lammps/validate_shear2d_flow_curve.py \\
        --lifetimes /path/to/runs --figure figures/shear2d_flow_lifetime.png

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
    ap.add_argument("--lifetimes", type=Path, nargs="+", default=None,
                    help="only analyse the stress-controlled runs under these directories: the strain "
                         "each start flowed before it jammed")
    ap.add_argument("--hazard-window", type=float, nargs=2, default=[0.2, 2.5], metavar=("START", "SPLIT"),
                    help="--lifetimes: compare the jams per unit strain in (START, SPLIT] and after SPLIT")
    ap.add_argument("--hazard-starts", type=int, default=10,
                    help="--lifetimes: pool the targets with at least this many starts for the hazard")
    args = ap.parse_args(argv)
    if args.lifetimes:
        return lifetimes(args)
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


def per_target(target, sigma, rate, flowing, rate_min):
    """Means over the starts of each target stress, over the starts still flowing at the end of their run.

    ``flowing`` marks those starts (:func:`flow_lifetime`); a start that
    flowed and then jammed is not one of them, although the mean rate of its
    second half may lie above the controller's floor.  Returns the sorted
    targets, the mean stress and mean rate of the flowing starts (where none
    flowed: the mean residual stress of all starts and the floor
    ``rate_min``), the number of flowing starts and the standard error of
    the mean rate (NaN with fewer than two).
    """
    out = []
    for t in np.unique(target):
        at = target == t
        flow = at & flowing
        use = flow if flow.any() else at
        n = int(flow.sum())
        sem = float(np.std(rate[use], ddof=1) / np.sqrt(n)) if n >= 2 else float("nan")
        r = float(np.mean(rate[use])) if n else float(rate_min)
        out.append((t, float(np.mean(sigma[use])), r, n, sem))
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
    from contactnet.simulators.lammps import Shear2DInertial

    r0 = Shear2DInertial.initial_rate if args.initial_rate is None else args.initial_rate
    rate_min = Shear2DInertial.rate_min
    state = {(r["phi"], r["target"], r["seed"]): r["jammed"] for r in stress_runs([args.outdir])
             if r["initial_rate"] == r0}
    flowing = np.array([not state[(p, t, s)] for p, t, s in zip(cols["phi"], cols["stress"], cols["seed"])])
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = {}
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for phi in sorted(set(cols["phi"].tolist())):
        sel = cols["phi"] == phi
        target, sigma, rate, n_flow, rate_sem = per_target(cols["stress"][sel], cols["shear_stress"][sel],
                                                            cols["rate"][sel], flowing[sel], rate_min)
        entry = {"target": target.tolist(), "shear_stress": sigma.tolist(), "rate": rate.tolist(),
                 "rate_sem": rate_sem.tolist(), "flowing_starts": n_flow.tolist(),
                 "starts": int(args.repeats), "rate_decreases_with_stress": bool(np.any(np.diff(rate) < 0))}
        jammed = n_flow == 0                         # every start ended pinned at the controller's rate_min
        ok = ~jammed
        entry["jammed_targets"] = target[jammed].tolist()
        (points,) = ax.loglog(sigma[ok], rate[ok], "o", label=f"phi = {phi:g}")
        if jammed.any():
            ax.loglog(sigma[jammed], rate[jammed], "v", color=points.get_color(), mfc="none",
                      label=f"phi = {phi:g}: jammed by the end (at rate_min)")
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


def flow_lifetime(rate, strain, rate_min):
    """Where a stress-controlled start jammed: ``(jammed, strain_at_jam)``.

    A start is jammed when its rate sits at the controller's floor
    (``rate <= rate_min``, within 50 %) in the last row; it jammed at the
    strain where that final stretch at the floor began.  A start still
    flowing at the end is censored: ``(False, total strain)``.
    """
    strain = np.asarray(strain)
    first = final_floor_start(rate, rate_min)
    if first == len(strain):
        return False, float(strain[-1])
    return True, float(strain[first])


def final_floor_start(rate, rate_min) -> int:
    """Index of the first row of the final stretch at the controller's floor (``len(rate)`` when not at it).

    The floor is ``rate <= rate_min`` within 50 %; :func:`flow_lifetime`
    and :func:`transient_mean` both cut a start's rows here.
    """
    floor = np.asarray(rate) <= 1.5 * rate_min
    if not floor[-1]:
        return len(floor)
    moving = np.flatnonzero(~floor)
    return 0 if len(moving) == 0 else int(moving[-1]) + 1


def transient_mean(rate, shear_stress, rate_min):
    """Means of the rate and of the shear stress over a stress-controlled start's flow before it jammed.

    The seed's recipe for the S-shape under stress control: at each target
    stress, average the rate over the transient flow (Grob, Heussinger and
    Zippelius, Phys. Rev. E 89, 050201(R) (2014), stress-controlled
    simulations of the unstable region).  The rows are of equal duration,
    so the mean of the per-row rate over the rows before the final stretch
    at the controller's floor (:func:`flow_lifetime`) is the strain flowed
    over the time it took; a start still flowing at the end is averaged
    over its whole run, and one pinned at the floor from its first row
    gives its first row.
    """
    rate, shear_stress = np.asarray(rate), np.asarray(shear_stress)
    end = max(final_floor_start(rate, rate_min), 1)
    return float(np.mean(rate[:end])), float(np.mean(shear_stress[:end]))


#: A start's transient flow counts as the material's (not the controller's) when it lasts this many descent strains.
DESCENT_FACTOR = 10.0


def descent_strain(initial_rate, control_every, timestep):
    """The strain a start flows while the controller lowers its rate at the fastest (halving per interval).

    From ``initial_rate`` down to the floor the controller's rate at most
    halves per control interval of ``control_every * timestep``, so a start
    that jams at once still flows ``2 initial_rate control_every timestep``
    (0.05 for the defaults 1e-3, 500, 0.05).  Its transient average is the
    controller's descent, not the material's flow.
    """
    return 2.0 * initial_rate * control_every * timestep


def stress_runs(dirs):
    """One row per stress-controlled ``shear2d_inertial`` start found under ``dirs`` (``*/done.json``).

    Each row has ``phi``, ``target``, ``seed``, ``initial_rate``, ``jammed``
    (:func:`flow_lifetime`), ``strain`` (where it jammed, or its total strain
    when still flowing), ``transient_rate`` and ``transient_shear_stress``
    (:func:`transient_mean`), ``beyond_descent`` (it flowed more than
    ``DESCENT_FACTOR`` times the controller's :func:`descent_strain`),
    ``final_shear_stress`` and ``run`` (``<dir>/<point>``).  The same
    start found twice (the same phi, target, seed and initial rate) is kept
    once.
    """
    from contactnet.io import SnapshotStore
    from contactnet.simulators.lammps import Shear2DInertial

    runs = {}
    for top in dirs:
        for done in sorted(Path(top).glob("*/done.json")):
            info = json.loads(done.read_text())
            par = info["params"]
            if info.get("scene") != "shear2d_inertial" or "stress" not in par:
                continue
            with SnapshotStore(done.parent / "store.h5") as st:
                ts = st.table("timeseries")
            rate_min = par.get("rate_min", Shear2DInertial.rate_min)
            jammed, at = flow_lifetime(ts["rate"], ts["strain"], rate_min)
            mean_rate, mean_stress = transient_mean(ts["rate"], ts["shear_stress"], rate_min)
            r0 = par.get("initial_rate", Shear2DInertial.initial_rate)
            descent = descent_strain(r0, par.get("control_every", Shear2DInertial.control_every),
                                     par.get("timestep", Shear2DInertial.timestep))
            runs[(par["phi"], par["stress"], par.get("seed", 0), r0)] = {
                "phi": par["phi"], "target": par["stress"], "seed": par.get("seed", 0), "initial_rate": r0,
                "jammed": jammed, "strain": at, "transient_rate": mean_rate, "transient_shear_stress": mean_stress,
                "beyond_descent": bool(at > DESCENT_FACTOR * descent),
                "final_shear_stress": float(ts["shear_stress"][-1]),
                "run": f"{Path(top).name}/{done.parent.name}"}
    return sorted(runs.values(), key=lambda r: (r["phi"], r["initial_rate"], r["target"], r["seed"]))


def hazards(rows, start: float, split: float) -> dict:
    """Is jamming a constant-hazard (exponential-lifetime) process in strain?  Two windows compared.

    Over the starts that flowed past ``start`` (those that jammed before it
    never left the start-up), the jams per unit strain flowed in
    ``(start, split]`` and after ``split``.  A metastable flowing state that
    decays at random has the same hazard in both; ``expected_late`` is the
    number of late jams the early hazard predicts, and ``p_at_most_late``
    the Poisson probability of seeing at most the observed number.
    """
    import math

    late = [r for r in rows if r["strain"] > start]
    early_jams = sum(r["jammed"] and r["strain"] <= split for r in late)
    early_exposure = sum(min(r["strain"], split) - start for r in late)
    at_risk = [r for r in late if r["strain"] > split]
    late_jams = sum(r["jammed"] for r in at_risk)
    late_exposure = sum(r["strain"] - split for r in at_risk)
    h = early_jams / early_exposure if early_exposure > 0 else float("nan")
    mu = h * late_exposure
    p = math.exp(-mu) * sum(mu ** k / math.factorial(k) for k in range(late_jams + 1)) if mu == mu else float("nan")
    return {"start": start, "split": split, "starts": len(rows), "past_start": len(late),
            "early_jams": int(early_jams), "early_exposure": early_exposure,
            "early_hazard": h, "at_risk_late": len(at_risk), "late_jams": int(late_jams),
            "late_exposure": late_exposure, "late_hazard": late_jams / late_exposure if late_exposure > 0 else
            float("nan"), "expected_late": mu, "p_at_most_late": p}


def lifetimes(args):
    """The strain every stress-controlled start under ``args.lifetimes`` flowed before it jammed (no runs)."""
    rows = stress_runs(args.lifetimes)
    if not rows:
        raise SystemExit(f"no stress-controlled shear2d_inertial runs under {[str(p) for p in args.lifetimes]}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = {}
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10.5, 4))
    for phi, r0 in sorted({(r["phi"], r["initial_rate"]) for r in rows}):
        sel = [r for r in rows if r["phi"] == phi and r["initial_rate"] == r0]
        t = np.array([r["target"] for r in sel])
        jam = np.array([r["jammed"] for r in sel])
        g = np.array([r["strain"] for r in sel])
        rt = np.array([r["transient_rate"] for r in sel])
        real = np.array([r["beyond_descent"] for r in sel])
        (pts,) = ax.loglog(t[jam], g[jam], "o", label=f"phi = {phi:g}, from rate {r0:g}")
        ax.loglog(t[~jam], g[~jam], "^", mfc="none", color=pts.get_color())
        group = {}
        for x in np.unique(t):
            at = t == x
            use = at & real
            n = int(use.sum())
            group[f"{x:g}"] = {
                "starts": int(at.sum()), "jammed": int(jam[at].sum()),
                "strain_at_jam": sorted(g[at & jam].tolist()), "strain_still_flowing": sorted(g[at & ~jam].tolist()),
                "transient_starts": n,
                "transient_rate_mean": float(rt[use].mean()) if n else float("nan"),
                "transient_rate_sem": float(rt[use].std(ddof=1) / np.sqrt(n)) if n >= 2 else float("nan")}
        targets = np.array([x for x in np.unique(t) if group[f"{x:g}"]["transient_starts"]])
        mean = np.array([group[f"{x:g}"]["transient_rate_mean"] for x in targets])
        sem = np.array([group[f"{x:g}"]["transient_rate_sem"] for x in targets])
        # a decrease of the transient-averaged rate between neighbouring targets, beyond twice its combined error
        drop = -np.diff(mean) / np.hypot(sem[1:], sem[:-1])
        key = f"phi={phi:g},initial_rate={r0:g}"
        summary[key] = dict(group, transient_rate_decreases=bool(
            np.any(np.nan_to_num(drop, nan=0.0) > 2.0)), transient_rate_max_drop_in_sem=float(np.nanmax(drop))
            if np.isfinite(drop).any() else float("nan"))
        many = [x for x in np.unique(t) if (t == x).sum() >= args.hazard_starts]
        if many:                        # targets with enough starts: the hazard of jamming, early against late
            summary[key]["hazard"] = dict(
                hazards([r for r in sel if r["target"] in many], *args.hazard_window), targets=[float(x) for x in many])
        if len(targets):
            ax2.errorbar(targets, mean, yerr=np.nan_to_num(sem), fmt="-", color=pts.get_color(), lw=0.8, capsize=2)
        ax2.loglog(t[jam & real], rt[jam & real], "o", color=pts.get_color(), ms=4)
        ax2.loglog(t[~jam], rt[~jam], "^", mfc="none", color=pts.get_color(), ms=4)
        ax2.loglog(t[~real], rt[~real], "x", color=pts.get_color(), ms=4, alpha=0.5)
    ax.set_xlabel("target shear stress sigma* (k_n)")
    ax.set_ylabel("strain flowed")
    ax.set_title("strain where each start jammed\n(open triangles: still flowing at the end)", fontsize=9)
    ax.legend(fontsize=7)
    ax2.set_xlabel("target shear stress sigma* (k_n)")
    ax2.set_ylabel("rate averaged over the flow before jamming")
    ax2.set_title("the seed's S-shape recipe: rate averaged over the transient flow\n"
                  f"(x: jammed within {DESCENT_FACTOR:g} controller descents, left out of the mean +- s.e.)",
                  fontsize=9)
    fig.suptitle("shear2d_inertial under stress control", fontsize=10)
    fig.tight_layout()
    args.figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.figure, dpi=110)
    args.figure.with_suffix(".json").write_text(json.dumps({"groups": summary, "runs": rows}, indent=1))
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
