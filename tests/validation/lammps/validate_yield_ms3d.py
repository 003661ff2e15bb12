"""Validation (not CI): strain to the next mechanically stable packing, gamma_ms, of sheared frictionless spheres.

The Letter on the yielding transition of granular media (O'Hern group)
reports for the 3D protocol (Fig. 1, 200 initial MS packings per L): roughly
exponential P(gamma_ms) for small L, and <gamma_ms>(Sigma, L) growing with L
near Sigma_c ~ 0.11 as ~L^0.6, flattening with L below Sigma_c and growing
strongly above it.

This script runs :func:`contactnet.workflows.lammps_runs.yield_ms_batch`
(each initial packing compressed once and sheared at every Sigma), writes
the per-run table and the statistics, and draws P(gamma_ms) and
<gamma_ms>(L)::

    nice -n 19 .venv/bin/python tests/validation/lammps/validate_yield_ms3d.py \\
        --outdir /path/to/runs --L 3 4 5 6 --sigma 0.09 0.11 0.13 --packings 50 --workers 1

Re-running with more sizes, Sigmas or packings reuses every finished run.
``--finished-only`` tabulates what is finished without running anything, and
``--collapse`` adds a finite-size collapse of <gamma_ms>(Sigma, L)::

    .venv/bin/python tests/validation/lammps/validate_yield_ms3d.py --outdir /path/to/runs \\
        --L 4 5 6 7 8 --sigma 0.09 0.11 0.13 --finished-only --collapse --figure /tmp/yms.png

writes ``/tmp/yms.png`` (P(gamma_ms) of those runs) and the collapse beside it, ``/tmp/yms_collapse.png``
and ``.json`` (``--collapse PATH`` draws it elsewhere).

Results are recorded in ``tests/validation/lammps/README.md``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from contactnet.workflows import Executor
from contactnet.workflows import rows_to_columns
from contactnet.workflows.lammps_runs import gamma_ms_statistics, yield_ms_batch

HERE = Path(__file__).resolve().parent


def finished_runs(outdir: Path, sizes, sigmas) -> dict:
    """The rows of every finished run under ``outdir`` (their ``*.done.json``) for these L and Sigma."""
    rows = []
    for L in sizes:
        for done in sorted((outdir / f"L{L}").glob("seed*/Sigma*.done.json")):
            row = json.loads(done.read_text())["row"]
            if any(abs(row["Sigma"] - s) < 1e-12 for s in sigmas):
                rows.append(row)
    return rows_to_columns(rows, first=("Sigma", "L", "repeat", "seed", "gamma_ms", "status_code"))


def collapse(cols, min_runs: int = 20, n_bootstrap: int = 30, seed: int = 0, figure_path: Path | None = None) -> dict:
    """Houdayer-Hartmann collapses of ``<gamma_ms>(Sigma, L) = L^(beta/nu) f((Sigma - Sigma_c) L^(1/nu))``.

    The paper (Table I) collapses its 3D data with Sigma_c = 0.1125,
    nu ~ 1.5 and beta/nu ~ 0.6.  Groups ``(Sigma, L)`` with fewer than
    ``min_runs`` runs that found an MS packing are left out (a few runs give
    no error bar worth the name).  Two fits: every parameter free, and nu
    fixed at the paper's 1.5; parameter errors from ``n_bootstrap`` run
    resamples (:func:`contactnet.rheology.yield_scaling`).  With
    ``figure_path``, draws the data and the nu = 1.5 collapse there
    (:func:`contactnet.plotting.plot_scaling_collapse`).
    """
    from contactnet.rheology import yield_scaling, yield_statistics

    sig = np.asarray(cols["Sigma"], dtype=float)
    size = np.asarray(cols["L"], dtype=float)
    g = np.asarray(cols["gamma_ms"], dtype=float)
    ok = np.isfinite(g)
    keep = ok.copy()
    for s, L in {(a, b) for a, b in zip(sig[ok], size[ok])}:
        at = ok & (sig == s) & (size == L)
        if at.sum() < min_runs:
            keep[at] = False
    groups = sorted({(float(a), int(b)) for a, b in zip(sig[keep], size[keep])})
    out = {"min_runs": min_runs, "n_bootstrap": n_bootstrap, "groups": [list(x) for x in groups]}
    stats = yield_statistics(g[keep], sig[keep], size[keep], n_bootstrap=200, seed=seed)
    for name, fixed in (("free", None), ("nu=1.5", {"nu": 1.5})):
        r = yield_scaling(stats, fixed=fixed, n_bootstrap=n_bootstrap, seed=seed)
        out[name] = {"Sigma_c": r.critical, "Sigma_c_err": r.critical_err, "nu": r.nu, "nu_err": r.nu_err,
                     "beta_over_nu": r.size_exponent, "beta_over_nu_err": r.size_exponent_err, "cost": r.cost,
                     "n_overlap": r.n_overlap, "collapses": r.collapses}
    if figure_path is not None:         # the last fit, nu = 1.5
        from contactnet.plotting import plot_scaling_collapse

        fig = plot_scaling_collapse(r, logy=True, size=(9, 3.6), dpi=110,
                                    title=f"<gamma_ms>(Sigma, L), L = {min(size[keep]):g}-{max(size[keep]):g}: "
                                          f"collapse with nu fixed at 1.5 (cost {r.cost:.2f})")
        fig.savefig(figure_path)
    return out


def figure(cols, stats, path: Path, dim: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sig = np.asarray(cols["Sigma"])
    size = np.asarray(cols["L"])
    g = np.asarray(cols["gamma_ms"])
    sigmas = sorted(set(sig.tolist()))
    fig, axes = plt.subplots(1, len(sigmas) + 1, figsize=(4 * (len(sigmas) + 1), 3.6))
    for ax, s in zip(axes, sigmas):
        for L in sorted(set(size.tolist())):
            sel = (sig == s) & (size == L) & np.isfinite(g)
            if sel.sum() < 2:
                continue
            x = np.sort(g[sel])
            ax.semilogy(x, 1.0 - np.arange(len(x)) / len(x), drawstyle="steps-post", label=f"L = {L:g}")
        ax.set_title(f"Sigma = {s:g}")
        ax.set_xlabel("gamma_ms")
        ax.set_ylabel("P(> gamma_ms)")
        ax.legend(fontsize=7)
    ax = axes[-1]
    for s in sigmas:
        sel = stats["Sigma"] == s
        ax.errorbar(stats["L"][sel], stats["gamma_ms_mean"][sel], yerr=stats["gamma_ms_sem"][sel], marker="o",
                    capsize=2, label=f"Sigma = {s:g}")
    Ls = np.array(sorted(set(size.tolist())), dtype=float)
    near = min(sigmas, key=lambda x: abs(x - 0.11))          # anchor L^0.6 on the series nearest Sigma_c
    anchor = (stats["Sigma"] == near) & (stats["L"] == Ls.min())
    if len(Ls) and anchor.any() and np.isfinite(stats["gamma_ms_mean"][anchor]).all():
        ax.plot(Ls, float(stats["gamma_ms_mean"][anchor][0]) * (Ls / Ls.min()) ** 0.6, "k--", lw=1,
                label=f"~ L^0.6 (from Sigma = {near:g}, L = {Ls.min():g})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(Ls, [f"{x:g}" for x in Ls])
    ax.minorticks_off()
    ax.set_xlabel("L")
    ax.set_ylabel("<gamma_ms> (runs that found an MS packing)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.suptitle(f"yield_ms{dim}d: strain to the next MS packing")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", default="validation_yield_ms", type=Path)
    ap.add_argument("--L", type=int, nargs="+", default=[3, 4, 5, 6])
    ap.add_argument("--sigma", type=float, nargs="+", default=[0.09, 0.11, 0.13])
    ap.add_argument("--packings", type=int, default=50)
    ap.add_argument("--steps", type=int, default=3_000_000)
    ap.add_argument("--dim", type=int, default=3)
    ap.add_argument("--strain-limit", type=float, default=2.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--figure", type=Path, default=None)
    ap.add_argument("--finished-only", action="store_true",
                    help="tabulate the runs already finished under OUTDIR (run nothing)")
    ap.add_argument("--collapse", nargs="?", const=True, default=None, type=Path, metavar="FIGURE",
                    help="also fit a finite-size collapse of <gamma_ms>(Sigma, L) (groups of >= --min-runs runs) "
                         "and draw it to FIGURE (default: beside --figure, *_collapse.png) with a .json beside it")
    ap.add_argument("--min-runs", type=int, default=20)
    ap.add_argument("--bootstrap", type=int, default=30, help="run resamples for the collapse's errors")
    args = ap.parse_args(argv)
    fig = args.figure or HERE / "figures" / f"yield_ms{args.dim}d_gamma_ms.png"
    t0 = time.time()
    if args.finished_only:
        cols = finished_runs(args.outdir, args.L, args.sigma)
        stats = gamma_ms_statistics(cols)
    else:
        cols, stats = yield_ms_batch(args.sigma, args.L, args.packings, args.outdir, dim=args.dim, steps=args.steps,
                                     params={"strain_limit": args.strain_limit},
                                     executor=Executor(workers=args.workers))
    summary = {k: np.asarray(v).tolist() for k, v in stats.items()}
    if args.collapse:                   # a figure and a .json of its own, beside the P(gamma_ms) figure
        path = (args.collapse if isinstance(args.collapse, Path) else
                fig.with_name(fig.stem.replace("_gamma_ms", "") + "_collapse.png"))
        path.parent.mkdir(parents=True, exist_ok=True)
        path.with_suffix(".json").write_text(json.dumps(
            dict(collapse(cols, args.min_runs, args.bootstrap, figure_path=path), L=args.L, Sigma=args.sigma),
            indent=1))
        print(f"collapse: {path} and {path.with_suffix('.json')}")
    summary["wall_time_s"] = time.time() - t0
    print(json.dumps(summary, indent=1))
    fig.parent.mkdir(parents=True, exist_ok=True)
    figure(cols, stats, fig, args.dim)
    fig.with_suffix(".json").write_text(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
