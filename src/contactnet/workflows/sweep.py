"""A grid of simulations (phi x stress), each analysed, gathered into one flow-curve table.

Each grid point is one task (a :class:`SweepTask`, a few numbers and paths),
run by any :class:`~contactnet.workflows.Executor`: the worker simulates into
``OUTDIR/<point>/store.h5``, analyses its frames, writes the analysis table
into the store, and returns one row of steady-state averages.  A finished
point leaves ``OUTDIR/<point>/done.json`` (the row and the run summary); a
re-run skips those points and reads their rows, and an interrupted point
resumes from its checkpoint.  Grid values are matched to finished or
interrupted points within a relative tolerance (:data:`VALUE_RTOL`), so the
values as the folder names print them (``--stress 3.16228`` for
``log:1:10:3``) find the same points.

A point near shear jamming ends: the engine stops a stress-controlled run
with status ``"jammed"`` when the strain has not advanced by
``jamming_strain`` within ``jamming_time`` (or ``jamming_steps``), see
:meth:`contactnet.simulators.lfdem2d.Simulation.run`; the point's row then
has ``jammed = 1`` and ``final_strain`` below the strain asked for.

Viscosities: ``eta_r`` is the mean of the *instantaneous* relative
viscosity sigma / (eta_0 rate(t)) over the steady-state samples (LF-DEM's
convention; samples with rate <= 0 left out), ``eta_r_std`` their standard
deviation; ``eta_r_mean_rate`` is sigma / (eta_0 <rate>), the viscosity of
the mean rate.  The two differ when the rate fluctuates (the mean of 1/rate
exceeds 1/<rate>), strongly so near shear jamming.

The flow curve (one row per point, sorted by phi then stress) is written to
``OUTDIR/flow_curve.csv`` and, as 1-D datasets, to the group ``flow_curve/``
of ``OUTDIR/flow_curve.h5``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._compare import VALUE_RTOL, same_values
from .._results import result_dataclass
from ..errors import ConfigError
from .analyze import COLUMN_ORDER, AnalysisOptions, summarize
from .parallel import Executor, run_tasks
from .simulate import RunSpec, _dump, result_dict, run_simulation
from .sources import FrameSelection, InputSpec, iter_frames
from .table import rows_to_columns, write_csv, write_table

__all__ = ["SweepTask", "SweepResult", "sweep_tasks", "run_sweep_point", "run_sweep", "steady_state",
           "FLOW_CURVE_GROUP", "FLOW_CURVE_DOCS", "point_name", "same_values", "VALUE_RTOL"]

FLOW_CURVE_GROUP = "flow_curve"
DONE_FILE = "done.json"


#: Units and meaning of the flow-curve columns (HDF5 attributes of ``flow_curve/``).
FLOW_CURVE_DOCS = {
    "phi": ("1", "area fraction of the run"),
    "stress": ("sigma_0", "imposed shear stress sigma_xy"),
    "eta_r": ("1 (eta / eta_0)", "mean over the steady-state samples of the instantaneous relative viscosity "
              "sigma / (eta_0 rate(t)) (LF-DEM's convention; samples with rate <= 0 left out)"),
    "eta_r_std": ("1 (eta / eta_0)", "standard deviation of the instantaneous eta_r over the same samples "
                  "(the fluctuation, not the error of the mean)"),
    "eta_r_mean_rate": ("1 (eta / eta_0)", "sigma / (eta_0 <rate>): the viscosity of the mean rate "
                        "(<= eta_r; the two differ when the rate fluctuates)"),
    "rate": ("rate_0 = sigma_0 / eta_0", "mean shear rate over the steady-state samples"),
    "rate_std": ("rate_0 = sigma_0 / eta_0", "standard deviation of the shear rate over the same samples"),
    "shear_stress": ("sigma_0", "mean measured shear stress (equals 'stress' under stress control)"),
    "z_frictional": ("contacts per particle", "mean frictional contacts per particle (engine time series)"),
    "frictional_fraction": ("1", "mean fraction of contacts that are frictional (engine time series)"),
    "n_samples": ("count", "time-series samples after the transient"),
    "jammed": ("flag (0/1)", "1 when the run stopped shear-jammed (status 'jammed') or its rate reached <= 0 "
               "after the transient"),
    "final_strain": ("1", "strain at which the run ended (below the strain asked for when it jammed)"),
    "f_rig": ("1", "<m_rig> over the steady-state frames"),
    "var_m_rig": ("1", "variance of m_rig over the steady-state frames"),
    "z_mean": ("contacts per particle", "<Z> of the frictional graph over the steady-state frames"),
    "z2_mean": ("contacts^2 per particle", "<Z^2> of the frictional graph"),
    "molloy_reed_s": ("particles", "Molloy-Reed s from <Z>, <Z^2>"),
    "largest_cluster_fraction": ("1", "mean largest frictional cluster / N"),
    "z_net": ("contacts per particle", "mean Z_net (Henkes et al.)"),
    "p_nonsliding": ("1", "mean non-sliding / frictional contacts"),
    "anisotropy_mean": ("1", "mean fabric anisotropy A"),
    "n_frames": ("count", "frames after the transient that were analysed"),
}


def point_name(phi: float, stress: float) -> str:
    """Directory name of a grid point, e.g. ``phi0.7600_stress50``.

    See Also
    --------
    run_sweep
    """
    return f"phi{phi:.4f}_stress{stress:g}"


@dataclass(frozen=True)
class SweepTask:
    """One grid point: the run to do and where; small and picklable.

    See Also
    --------
    sweep_tasks : makes them
    run_sweep_point : runs one
    """

    phi: float
    stress: float
    run: RunSpec
    transient: float
    options: AnalysisOptions
    quiet: bool = True          #: False: the engine's progress lines (serial sweeps, the demo)


@result_dataclass
class SweepResult:
    """What :func:`run_sweep` returns: the flow-curve columns and where they were written.

    See Also
    --------
    run_sweep : returns it
    """

    columns: dict
    csv_path: Path
    h5_path: Path
    n_runs: int
    n_skipped: int

    @property
    def n_run(self) -> int:
        """Points simulated by this call."""
        return self.n_runs - self.n_skipped


def steady_state(series: dict, transient: float) -> dict:
    """Averages of a simulator time series over strain >= ``transient``.

    Parameters
    ----------
    series : dict of str to numpy.ndarray
        The store's ``timeseries`` table (``strain``, ``rate``, ``eta_r``,
        ``shear_stress``, ``n_contacts``, ``n_frictional``, ``z_frictional``).
    transient : float
        Strain discarded at the start.

    Returns
    -------
    dict
        ``eta_r`` (the mean of the instantaneous sigma / (eta_0 rate), LF-DEM's
        convention) and ``eta_r_std``, ``eta_r_mean_rate`` (sigma / (eta_0
        <rate>)), ``rate`` and ``rate_std``, ``shear_stress``,
        ``frictional_fraction`` (frictional / all contacts), ``z_frictional``,
        ``n_samples``, and ``jammed`` (1 when the rate was ever <= 0 after the
        transient).  Rows with rate <= 0 are left out of the eta_r average.

    See Also
    --------
    run_sweep_point
    """
    strain = np.asarray(series.get("strain", []), dtype=float)
    keep = strain >= transient
    out = {"n_samples": int(keep.sum())}
    rate = np.asarray(series["rate"], dtype=float)[keep] if "rate" in series else np.zeros(0)
    flowing = rate > 0 if len(rate) else np.ones(int(keep.sum()), dtype=bool)
    out["jammed"] = int(bool(len(rate)) and bool(np.any(rate <= 0)))

    def mean(name, mask=None):
        if name not in series:
            return math.nan
        x = np.asarray(series[name], dtype=float)[keep]
        if mask is not None:
            x = x[mask]
        x = x[np.isfinite(x)]
        return float(x.mean()) if len(x) else math.nan

    out["eta_r"] = mean("eta_r", flowing)
    if "eta_r" in series:
        x = np.asarray(series["eta_r"], dtype=float)[keep][flowing]
        out["eta_r_std"] = float(np.nanstd(x)) if len(x) else math.nan
    out["rate"] = mean("rate")
    if len(rate):
        out["rate_std"] = float(np.std(rate[np.isfinite(rate)])) if np.isfinite(rate).any() else math.nan
    out["shear_stress"] = mean("shear_stress")
    out["eta_r_mean_rate"] = (out["shear_stress"] / out["rate"] if np.isfinite(out["rate"]) and out["rate"] > 0
                              else math.nan)
    out["z_frictional"] = mean("z_frictional")
    if "n_frictional" in series and "n_contacts" in series:
        nf = np.asarray(series["n_frictional"], dtype=float)[keep]
        nc = np.asarray(series["n_contacts"], dtype=float)[keep]
        ok = nc > 0
        out["frictional_fraction"] = float(np.mean(nf[ok] / nc[ok])) if ok.any() else math.nan
    return out


def run_sweep_point(task: SweepTask) -> dict:
    """Simulate, analyse and summarise one grid point (skipped when already done).

    Returns
    -------
    dict
        ``phi``, ``stress``, ``skipped`` (1 when read from ``done.json``),
        the :func:`steady_state` averages and the analysis summary over the
        steady-state frames (``f_rig``, ``var_m_rig``, ``z_mean``, ``z2_mean``,
        ``molloy_reed_s``, ``p``, ``z_net``, ``anisotropy_mean``).

    See Also
    --------
    run_sweep
    steady_state : the averages it keeps
    """
    from ..io import SnapshotStore
    from .analyze import analyze_snapshot

    store = Path(task.run.output)
    done = store.parent / DONE_FILE
    if done.exists():
        record = json.loads(done.read_text())
        if same_values(record.get("simulation"), task.run.simulation) and \
                same_values(record.get("strain"), task.run.strain):
            return dict(record["row"], skipped=1)
    run = _matching_checkpoint(task.run) if store.exists() else task.run
    result = run_simulation(run, resume=store.exists(), quiet=task.quiet)
    rows = []
    for k, snap, scalars in iter_frames(InputSpec(str(store), "store"), FrameSelection()):
        row = {"source": 0, "frame": k}
        row.update(analyze_snapshot(snap, task.options, scalars))
        rows.append(row)
    columns = rows_to_columns(rows, first=COLUMN_ORDER)
    steady = {k: v[columns["strain"] >= task.transient] for k, v in columns.items()} if "strain" in columns \
        else columns
    summary = summarize(steady) if rows else {"n_frames": 0}
    if rows:
        write_table(store, columns, sources=[str(store)], summary=summary)
    with SnapshotStore(store, "r") as st:
        series = st.table("timeseries") if "timeseries" in st.tables() else {}
    row = {"phi": float(task.phi), "stress": float(task.stress)}
    row.update(steady_state(series, task.transient))
    # a run stopped shear-jammed is a jammed point even when it stopped inside the transient
    row["jammed"] = int(row["jammed"] or result.status == "jammed")
    row["final_strain"] = float(result.strain)
    for key in ("f_rig", "var_m_rig", "z_mean", "z2_mean", "molloy_reed_s", "largest_cluster_fraction", "z_net",
                "p_nonsliding", "anisotropy_mean"):
        if key in summary:
            row[key] = summary[key]
    row["n_frames"] = int(summary["n_frames"])
    # the grid's own values (not a resumed checkpoint's full config), so that the next re-run matches them
    _dump(done, {"simulation": task.run.simulation, "strain": task.run.strain, "row": row,
                 "run": result_dict(result)})
    return dict(row, skipped=0)


def _matching_checkpoint(run: RunSpec) -> RunSpec:
    """The run as its store's checkpoint has it when the two agree within :data:`VALUE_RTOL`.

    A point interrupted with ``stress = 3.1622776601683795`` resumes when the
    grid now says ``3.16228``; a real change (another N, mu, seed) is an error
    naming the differing keys.
    """
    from ..io import SnapshotStore
    from ..simulators.lfdem2d import SimulationConfig

    try:
        with SnapshotStore(run.output, "r") as st:
            stored = st.metadata.get("config")
    except Exception:           # an unreadable store: the engine's own resume gives the precise error
        return run
    if not isinstance(stored, dict):
        return run
    wanted = run.config().to_dict()
    if same_values(stored, wanted):
        return RunSpec({k: v for k, v in stored.items() if v is not None}, run.strain, run.output)
    differ = sorted(k for k in set(stored) | set(wanted) if not same_values(stored.get(k), wanted.get(k)))
    raise ConfigError(f"{run.output} was started with other parameters ({', '.join(differ)} differ: "
                      + "; ".join(f"{k} = {stored.get(k)!r} there, {wanted.get(k)!r} now" for k in differ[:4])
                      + f"); delete {Path(run.output).parent} to re-run that point, or give the same values")


def sweep_tasks(phis, stresses, outdir, base: RunSpec, transient=None, options=None, quiet=True):
    """The grid's tasks, phi-major (lazily).

    Raises
    ------
    ConfigError
        Empty grids, non-positive stresses, no strain, or a base config that
        already sets ``rate`` (a sweep is stress-controlled).

    See Also
    --------
    run_sweep
    """
    phis, stresses = [float(p) for p in phis], [float(s) for s in stresses]
    if not phis or not stresses:
        raise ConfigError("a sweep needs at least one phi and one stress")
    if any(s <= 0 for s in stresses):
        raise ConfigError("sweep stresses must be > 0 (units of sigma_0)")
    if base.strain is None or not base.strain > 0:
        raise ConfigError("give the strain of each run (--strain or [run] strain = ...)")
    if base.simulation.get("rate") is not None:
        raise ConfigError("a sweep is stress-controlled; remove 'rate' from the base configuration")
    transient = 0.5 * base.strain if transient is None else float(transient)
    if not 0 <= transient < base.strain:
        raise ConfigError(f"the transient ({transient}) must lie in [0, strain = {base.strain})")
    mu = base.simulation.get("mu", 1.0)
    options = options or AnalysisOptions(mu=float(mu) if mu is not None else None)
    outdir = Path(outdir)
    for phi in phis:
        for stress in stresses:
            run = base.replace(phi=phi, stress=stress, output=str(outdir / point_name(phi, stress) / "store.h5"))
            run.config()            # fail early, in the driver, on an invalid point
            yield SweepTask(phi, stress, run, transient, options, quiet)


def run_sweep(phis, stresses, outdir, *, base: RunSpec, transient=None, options=None,
              executor: Executor | None = None, progress=None, on_result=None, quiet: bool = True) -> SweepResult:
    """Run the whole grid and write the flow-curve table.

    Parameters
    ----------
    phis, stresses : sequence of float
        The grid (stresses in units of sigma_0).
    outdir : str or Path
    base : RunSpec
        Every other simulation parameter (``n_particles``, ``mu``, ``seed``,
        ...) and the strain per run.
    transient : float, optional
        Strain discarded before averaging (default half the run).
    options : AnalysisOptions, optional
        Default: every analysis, ``mu`` from the base configuration.
    executor : Executor, optional
        Serial by default.
    progress : callable, optional
        ``progress(1)`` after each point.
    on_result : callable, optional
        ``on_result(row)`` with each point's row as it finishes.
    quiet : bool
        False: each run prints the engine's progress lines (meant for serial
        sweeps; parallel workers would interleave them).

    Returns
    -------
    SweepResult

    See Also
    --------
    run_sweep_point
    contactnet.plotting.plot_flow_curves : draws the result
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    tasks = list(sweep_tasks(phis, stresses, outdir, base, transient, options, quiet))
    def callback(row):
        if progress is not None:
            progress(1)
        if on_result is not None:
            on_result(row)

    rows = list(run_tasks(run_sweep_point, tasks, executor or Executor(workers=1), on_result=callback))
    rows.sort(key=lambda r: (r["phi"], r["stress"]))
    n_skipped = sum(int(r.get("skipped", 0)) for r in rows)
    columns = rows_to_columns(rows, first=("phi", "stress"))
    columns.pop("skipped", None)
    units = {k: FLOW_CURVE_DOCS[k][0] for k in columns if k in FLOW_CURVE_DOCS}
    h5 = write_table(outdir / "flow_curve.h5", columns, group=FLOW_CURVE_GROUP, units=units,
                     sources=[t.run.output for t in sorted(tasks, key=lambda t: (t.phi, t.stress))])
    _describe_flow_curve(h5)
    csv = write_csv(outdir / "flow_curve.csv", columns)
    return SweepResult(columns, csv, h5, len(rows), n_skipped)


def _describe_flow_curve(path) -> None:
    """Put the flow-curve meanings (:data:`FLOW_CURVE_DOCS`) on the columns' ``description`` attributes."""
    import h5py

    with h5py.File(path, "a") as f:
        g = f[FLOW_CURVE_GROUP]
        for name in g:
            if name in FLOW_CURVE_DOCS:
                g[name].attrs["description"] = FLOW_CURVE_DOCS[name][1]
