"""LAMMPS scenes as runs, decks, sweeps and batches: what ``contactnet simulate/sweep --engine lammps`` do.

A run file (TOML) for the LAMMPS engine::

    [simulation]
    engine = "lammps"
    scene = "bumpy_shear3d"      # shear2d_inertial, bumpy_shear3d, yield_ms3d, yield_ms2d
    n_particles = 3150           # any field of the scene's configuration class
    mu = 0.3
    load = 24000

    [run]
    steps = 200000               # production steps (yield_ms: the most shear steps)
    output = "run.h5"
    mpi = 1                      # mpiexec -n mpi

``--set KEY=VALUE`` pairs on the command line override the file.  A sweep
runs one LAMMPS process per grid point (and per repeat, with seeds
``seed, seed + 1, ...``) through the process pool or a Dask cluster
(:mod:`contactnet.workflows.parallel`) and gathers one row per run (the
scene's summary: ``gamma_ms`` and the final packing of the ``yield_ms``
scenes, steady-state means of the others).  :func:`yield_ms_batch` is that
sweep over ``(Sigma, L)`` with many initial packings each, plus the table of
``<gamma_ms>(Sigma, L)``.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import shutil
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError, ContactnetError
from .parallel import Executor, run_tasks, stop_requested
from .simulate import read_run_tables
from .._compare import VALUE_RTOL, differences, same_values
from .sweep import DONE_FILE
from .table import rows_to_columns, write_csv, write_table

__all__ = ["LammpsRunSpec", "parse_set", "load_lammps_run", "run_lammps", "write_lammps_deck", "LammpsSweepTask",
           "lammps_sweep", "run_lammps_point", "yield_ms_batch", "YieldMSPackingTask", "run_yield_ms_packing",
           "SweepTable", "gamma_ms_statistics", "DEFAULT_OUTPUT"]

DEFAULT_OUTPUT = "run.h5"
_RUN_KEYS = ("steps", "output", "mpi")


@dataclass(frozen=True)
class LammpsRunSpec:
    """One LAMMPS run: scene, parameters, steps, store, MPI processes (small and picklable).

    Parameters
    ----------
    scene : str
    params : dict
        Fields of the scene's configuration (validated by :meth:`config`).
    steps : int or None
    output : str
    mpi : int

    See Also
    --------
    load_lammps_run : builds it from TOML and flags.
    run_lammps : runs it.

    Examples
    --------
    >>> spec = LammpsRunSpec("yield_ms3d", {"L": 3}, 1000)
    >>> spec.replace(Sigma=0.12).params
    {'L': 3, 'Sigma': 0.12}
    """

    scene: str
    params: dict = field(default_factory=dict)
    steps: int | None = None
    output: str = DEFAULT_OUTPUT
    mpi: int = 1

    def config(self):
        """The validated scene configuration.

        Raises
        ------
        ConfigError
            Unknown scene, unknown or invalid parameters.

        See Also
        --------
        contactnet.simulators.lammps.scene : builds it.
        """
        from ..simulators.lammps import scene

        return scene(self.scene, **self.params)

    def replace(self, **changes) -> "LammpsRunSpec":
        """A copy with scene parameters (``L=...``) or ``steps``/``output``/``mpi``/``scene`` replaced.

        See Also
        --------
        config : the validated configuration of the copy.
        """
        params = dict(self.params)
        fields = {"scene": self.scene, "steps": self.steps, "output": self.output, "mpi": self.mpi}
        for key, value in changes.items():
            if key in fields:
                fields[key] = value
            else:
                params[key] = value
        return LammpsRunSpec(fields["scene"], params, fields["steps"], fields["output"], fields["mpi"])


def _value(text: str):
    low = text.strip().lower()
    if low in ("true", "yes"):
        return True
    if low in ("false", "no"):
        return False
    if low in ("none", "null", ""):
        return None
    try:
        number = float(text)
    except ValueError:
        return text.strip()
    if number.is_integer() and all(ch not in low for ch in ".e") and "inf" not in low and "nan" not in low:
        return int(number)
    return number


def parse_set(pairs) -> dict:
    """``["KEY=VALUE", ...]`` to a dict; values become int, float, bool, None or str.

    Raises
    ------
    ConfigError
        An entry without ``=`` or with an empty key.


    See Also
    --------
    load_lammps_run : takes the parsed pairs.

    Examples
    --------
    >>> parse_set(["L=5", "Sigma=0.11", "mu=inf", "seed=3"])
    {'L': 5, 'Sigma': 0.11, 'mu': inf, 'seed': 3}
    """
    out = {}
    for item in pairs or ():
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        key, value = item.split("=", 1)
        key = key.strip()
        if not key:
            raise ConfigError(f"--set {item!r}: the key is empty")
        out[key] = _value(value)
    return out


def load_lammps_run(path=None, *, scene=None, sets=None, steps=None, output=None, mpi=None,
                    complete: bool = True) -> LammpsRunSpec:
    """Build a :class:`LammpsRunSpec` from a TOML run file and/or command-line values.

    Parameters
    ----------
    path : str or Path, optional
        TOML with ``[simulation]`` (``scene`` and parameters; ``engine`` may
        say ``"lammps"``) and ``[run]`` (``steps``, ``output``, ``mpi``).
    scene : str, optional
        Overrides the file's scene.
    sets : dict, optional
        Parameters overriding the file's (from :func:`parse_set`).
    steps, output, mpi : optional
        Override ``[run]``.
    complete : bool
        Validate now (needs ``steps``); False for a sweep's base.

    Returns
    -------
    LammpsRunSpec

    Raises
    ------
    ConfigError
        No scene, unknown tables or keys, an engine other than lammps,
        invalid values, no steps.

    See Also
    --------
    LammpsRunSpec : what it returns.
    contactnet.workflows.simulate.load_run_config : the LF-DEM engine's.

    Examples
    --------
    >>> spec = load_lammps_run(scene="bumpy_shear3d", sets={"mu": 0.01}, steps=1000)
    >>> spec.config().mu, spec.steps
    (0.01, 1000)
    """
    sim, run = {}, {}
    if path is not None:
        sim, run = read_run_tables(path, _RUN_KEYS)
        engine = sim.pop("engine", "lammps")
        if engine != "lammps":
            raise ConfigError(f"{os.fspath(path)}: [simulation] engine = {engine!r}; this run file is for the "
                              "LAMMPS engine (engine = \"lammps\")")
    name = scene or sim.pop("scene", None)
    sim.pop("scene", None)
    if name is None:
        raise ConfigError("give the LAMMPS scene (--scene NAME or [simulation] scene = ...): shear2d_inertial, "
                          "bumpy_shear3d, yield_ms3d or yield_ms2d")
    sim.update(sets or {})
    for key, value in (("steps", steps), ("output", output), ("mpi", mpi)):
        if value is not None:
            run[key] = value
    n_steps = run.get("steps")
    spec = LammpsRunSpec(str(name), sim, None if n_steps is None else int(n_steps),
                         str(run.get("output", DEFAULT_OUTPUT)), int(run.get("mpi", 1)))
    spec.config()
    if spec.mpi < 1:
        raise ConfigError(f"mpi must be >= 1 (got {spec.mpi})")
    if complete and (spec.steps is None or spec.steps <= 0):
        raise ConfigError("give the number of steps (--steps N or [run] steps = ...), > 0")
    return spec


def run_lammps(spec: LammpsRunSpec, *, resume: bool = False, overwrite: bool = False, progress=None,
               quiet: bool = True, keep_files: bool = False, runtime=None):
    """Run (or resume) one LAMMPS scene into its store.

    Returns
    -------
    contactnet.simulators.lammps.LammpsRunResult

    Raises
    ------
    ConfigError, SimulationError, MissingDependencyError
        As :meth:`contactnet.simulators.lammps.LammpsSimulation.run`.

    See Also
    --------
    write_lammps_deck : the deck without running it.
    contactnet.simulators.lammps.LammpsSimulation.run : what it calls.

    Examples
    --------
    >>> result = run_lammps(load_lammps_run(scene="yield_ms2d", sets={"L": 3}, steps=100000))  # doctest: +SKIP
    """
    from ..simulators.lammps import LammpsSimulation

    if spec.steps is None:
        raise ConfigError("no number of steps was given")
    sim = LammpsSimulation(spec.config(), runtime=runtime, mpi=spec.mpi)
    return sim.run(spec.steps, spec.output, resume=resume, overwrite=overwrite, progress=progress, quiet=quiet,
                   keep_files=keep_files)


def write_lammps_deck(spec: LammpsRunSpec, directory) -> Path:
    """Write the run's deck into ``directory`` without running LAMMPS (``--write-deck``).

    Returns
    -------
    pathlib.Path
        The input script; ``README.txt`` beside it says how to run and analyse it.

    See Also
    --------
    run_lammps : runs the deck.

    Examples
    --------
    >>> import tempfile
    >>> path = write_lammps_deck(load_lammps_run(scene="yield_ms2d", steps=1000), tempfile.mkdtemp())
    >>> path.name
    'in.lammps'
    """
    from ..simulators.lammps import LammpsSimulation

    if spec.steps is None:
        raise ConfigError("give the number of steps of the deck (--steps N)")
    return LammpsSimulation(spec.config(), mpi=spec.mpi).write_deck(directory, spec.steps)


# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class LammpsSweepTask:
    """One run of a sweep: its grid values, repeat index and run spec (small and picklable).

    See Also
    --------
    lammps_sweep : makes and runs them.
    """

    values: dict
    repeat: int
    run: LammpsRunSpec
    keep_workdir: bool = False


@dataclass(frozen=True)
class SweepTable:
    """What :func:`lammps_sweep` returns: one row per run and where it was written.

    See Also
    --------
    lammps_sweep : returns it.
    """

    columns: dict
    csv_path: Path
    h5_path: Path
    n_runs: int
    n_skipped: int


def _flat(summary: dict) -> dict:
    row = {}
    for key, value in summary.items():
        if isinstance(value, dict):
            for k, v in value.items():
                if isinstance(v, (int, float, bool, np.number)):
                    row[f"{key}.{k}" if key != "steady_state" else k] = float(v)
        elif isinstance(value, (bool, np.bool_)):
            row[key] = float(value)
        elif isinstance(value, (int, float, np.number)):
            row[key] = float(value)
    return row


_STATUS_CODES = {"completed": 0, "ms": 1, "strain_limit": 2, "step_limit": 3, "no_initial_ms": 4}


def run_lammps_point(task: LammpsSweepTask) -> dict:
    """Run one sweep point (skipped when its ``done.json`` matches) and return its row.

    The row holds the grid values, ``repeat``, ``seed``, ``status_code``
    (0 completed, 1 MS packing found, 2 strain limit, 3 step limit, 4 no
    initial MS packing), ``skipped``, and the scene's numeric summary
    (``gamma_ms``, ``sigma_ratio``, ... or the steady-state means).

    See Also
    --------
    lammps_sweep : runs the points.
    """
    store = Path(task.run.output)
    done = store.parent / DONE_FILE
    record = {"scene": task.run.scene, "params": task.run.params, "steps": task.run.steps}
    row = _done_row(done, record)
    if row is not None:
        return dict(row, skipped=1)
    from ..simulators.lammps.driver import workdir_for

    resume = _resumable(store, workdir_for(store), task.run.config())
    result = run_lammps(task.run, resume=resume, overwrite=not resume, quiet=True)
    row = dict(task.values)
    row.update(repeat=task.repeat, seed=task.run.config().seed, status_code=_STATUS_CODES.get(result.status, -1))
    row.update(_flat(result.summary))
    if not task.keep_workdir:
        shutil.rmtree(result.workdir, ignore_errors=True)
    _write_done(done, record, row, result.status)
    return dict(row, skipped=0)


def _point_name(values: dict, repeat: int, repeats: int) -> str:
    parts = [f"{k}{v:g}" if isinstance(v, float) else f"{k}{v}" for k, v in values.items()]
    if repeats > 1:
        parts.append(f"r{repeat:04d}")
    return "_".join(parts) or "run"


def lammps_sweep(base: LammpsRunSpec, grid: dict, outdir, *, repeats: int = 1, executor: Executor | None = None,
                 progress=None, keep_workdirs: bool = False, name: str = "sweep", strain=None) -> SweepTable:
    """Run a LAMMPS scene at every point of a grid (and ``repeats`` seeds each) and tabulate the runs.

    Parameters
    ----------
    base : LammpsRunSpec
        Scene, fixed parameters and steps of every run (its ``seed``, default
        0, is the first repeat's; repeat ``r`` uses ``seed + r``).
    grid : dict of str to sequence
        Parameter -> values; the runs are the Cartesian product.
    outdir : str or Path
        Each run writes ``OUTDIR/<point>/store.h5``.
    repeats : int
    executor : Executor, optional
        Serial by default; each run is one LAMMPS process (``mpi = 1``).
    progress : callable, optional
        ``progress(1)`` after each run.
    keep_workdirs : bool
        Keep each run's LAMMPS directory (default: removed once its store is
        complete).
    name : str
        Base name of the table files ``OUTDIR/<name>.csv`` and ``OUTDIR/<name>.h5``
        (group ``<name>/``).
    strain : float, optional
        ``shear2d_inertial``: run each point for the steps that reach this
        strain at its rate (``Shear2DInertial.steps_for_strain``) instead of
        ``base.steps``.

    Returns
    -------
    SweepTable

    Raises
    ------
    ConfigError
        An empty grid value list, an invalid point (checked before anything
        runs), no steps, ``repeats < 1``.

    See Also
    --------
    yield_ms_batch : the (Sigma, L) batch with one compression per packing.
    run_lammps_point : one point.

    Examples
    --------
    >>> base = LammpsRunSpec("yield_ms2d", {"L": 3}, 100000)
    >>> table = lammps_sweep(base, {"Sigma": [0.05, 0.1]}, "sweep/", repeats=2)   # doctest: +SKIP
    """
    if strain is None and (base.steps is None or base.steps <= 0):
        raise ConfigError("give the number of steps of each run (--steps N)")
    repeats = int(repeats)
    if repeats < 1:
        raise ConfigError(f"repeats must be >= 1 (got {repeats})")
    for key, values in grid.items():
        if not len(values):
            raise ConfigError(f"the sweep over {key!r} has no values")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    seed0 = int(base.params.get("seed", 0))
    keys = list(grid)
    tasks = []
    for combo in itertools.product(*(list(grid[k]) for k in keys)):
        values = dict(zip(keys, combo))
        for r in range(repeats):
            point = _point_name(values, r, repeats)
            run = base.replace(**values, seed=seed0 + r, output=str(outdir / point / "store.h5"), mpi=1)
            cfg = run.config()      # fail early, in the driver, on an invalid point
            if strain is not None:
                if not hasattr(cfg, "steps_for_strain"):
                    raise ConfigError(f"scene {cfg.name!r} has no imposed rate; give --steps instead of --strain")
                run = run.replace(steps=cfg.steps_for_strain(strain))
            tasks.append(LammpsSweepTask(values, r, run, keep_workdirs))
    callback = None if progress is None else (lambda r: progress(1))
    rows = list(run_tasks(run_lammps_point, tasks, executor or Executor(workers=1), on_result=callback))
    n_skipped = sum(int(r.pop("skipped", 0)) for r in rows)
    columns = rows_to_columns(rows, first=tuple(keys) + ("repeat", "seed"))
    h5 = write_table(outdir / f"{name}.h5", columns, group=name, sources=[t.run.output for t in tasks])
    csv = write_csv(outdir / f"{name}.csv", columns)
    return SweepTable(columns, csv, h5, len(rows), n_skipped)


def gamma_ms_statistics(columns: dict) -> dict:
    """``<gamma_ms>`` per ``(Sigma, L)`` from a batch table.

    Runs without an MS packing (``gamma_ms`` NaN) are counted apart: the
    mean is over the runs that found one, ``ms_fraction`` is their share,
    and ``gamma_ms_lower`` treats the others as having reached their strain
    limit (a lower bound on the true mean).

    Returns
    -------
    dict of str to numpy.ndarray
        ``Sigma``, ``L``, ``n_runs``, ``ms_fraction``, ``gamma_ms_mean``,
        ``gamma_ms_sem``, ``gamma_ms_lower``.

    See Also
    --------
    yield_ms_batch : writes them beside the runs.

    Examples
    --------
    >>> import numpy as np
    >>> st = gamma_ms_statistics({"Sigma": np.array([0.1, 0.1]), "L": np.array([3, 3]),
    ...                           "gamma_ms": np.array([0.1, np.nan])})
    >>> st["gamma_ms_mean"].tolist(), st["ms_fraction"].tolist()
    ([0.1], [0.5])
    """
    sig = np.asarray(columns["Sigma"], dtype=float)
    size = np.asarray(columns["L"], dtype=float)
    g = np.asarray(columns["gamma_ms"], dtype=float)
    final = np.asarray(columns.get("final_strain", np.full(len(g), np.nan)), dtype=float)
    out = {k: [] for k in ("Sigma", "L", "n_runs", "ms_fraction", "gamma_ms_mean", "gamma_ms_sem",
                           "gamma_ms_lower")}
    for s, L in sorted(set(zip(sig.tolist(), size.tolist()))):
        sel = (sig == s) & (size == L)
        found = g[sel][np.isfinite(g[sel])]
        lower = np.where(np.isfinite(g[sel]), g[sel], np.abs(final[sel]))
        out["Sigma"].append(s)
        out["L"].append(L)
        out["n_runs"].append(int(sel.sum()))
        out["ms_fraction"].append(len(found) / max(int(sel.sum()), 1))
        out["gamma_ms_mean"].append(float(found.mean()) if len(found) else math.nan)
        out["gamma_ms_sem"].append(float(found.std(ddof=1) / math.sqrt(len(found))) if len(found) > 1 else math.nan)
        out["gamma_ms_lower"].append(float(np.nanmean(lower)) if np.isfinite(lower).any() else math.nan)
    return {k: np.asarray(v) for k, v in out.items()}


@dataclass(frozen=True)
class YieldMSPackingTask:
    """One initial packing of a :func:`yield_ms_batch`: compressed once, sheared at every ``Sigma``.

    See Also
    --------
    run_yield_ms_packing : runs one.
    yield_ms_batch : makes them.
    """

    L: int
    repeat: int
    seed: int
    sigmas: tuple
    dim: int
    params: dict
    steps: int
    root: str
    keep_workdirs: bool = False


def _done_row(done: Path, record: dict):
    """The row of a finished run recorded in ``done`` for the same ``record``, else None.

    A ``done.json`` that cannot be read (cut by a crash: empty, not JSON,
    no row) does not count: the run is made again, with a warning naming the
    file.  One that records another configuration is a ConfigError naming
    the keys that differ: a re-run never replaces a finished result made
    with other parameters.
    """
    if not done.exists():
        return None
    try:
        old = json.loads(done.read_text())
        row = old["row"]
    except (ValueError, KeyError, TypeError) as exc:
        warnings.warn(f"{done} is damaged ({type(exc).__name__}: {exc}); its run is made again", stacklevel=3)
        return None
    now = json.loads(json.dumps(record))
    if all(same_values(old.get(k), v, VALUE_RTOL) for k, v in now.items()):   # to the folder names' digits
        return row
    diff = differences({k: old.get(k) for k in now}, now, VALUE_RTOL)
    raise ConfigError(f"{done} records a run with another configuration: {'; '.join(diff)}; use another output "
                      f"directory, or remove {done} to run it again")


def _write_json(path: Path, data):
    """Write ``data`` as JSON to ``path`` whole or not at all (a temporary file, flushed to disk, then renamed)."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        f.write(json.dumps(data, default=float, sort_keys=True))
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _write_done(done: Path, record: dict, row: dict, status: str):
    _write_json(done, dict(record, row=row, status=status))


#: The file in ``ROOT/initial_ms/`` that records the configuration the initial MS packing was compressed with.
INITIAL_CONFIG = "config.json"


def _compression_config(name, cfg) -> dict:
    """What the initial MS packing of a ``yield_ms`` run depends on: its scene and every non-shear field."""
    return {"scene": name, "config": {k: v for k, v in json.loads(json.dumps(cfg.to_dict())).items()
                                      if k not in cfg.SHEAR_ONLY_FIELDS}}


def _check_initial(initial: Path, name, cfg):
    """Refuse an initial MS packing compressed with another configuration (naming the keys that differ).

    Packings from before this record existed (no ``config.json``) are taken
    as they are.
    """
    path = initial / INITIAL_CONFIG
    if not path.exists():
        return
    try:
        before = json.loads(path.read_text())
    except ValueError as exc:
        raise ConfigError(f"{path} is damaged ({exc}); remove {initial} to compress the packing again") from None
    now = _compression_config(name, cfg)
    if before == now:
        return
    what = "; ".join(differences(before, now))
    raise ConfigError(f"the initial MS packing in {initial} was compressed with another configuration: {what}; "
                      f"use another output directory, or remove {initial} and its Sigma*.done.json to start afresh")


def run_yield_ms_packing(task: YieldMSPackingTask) -> list:
    """Compress one initial packing to MS, then shear it at each ``Sigma`` (one row per ``Sigma``).

    The first ``Sigma``'s run compresses; its kept restart file of the
    initial MS packing (copied to ``ROOT/initial_ms/`` with the
    configuration it was made with) is the start of the runs at the other
    ``Sigma`` (:meth:`LammpsSimulation.run` with ``start_from``), so every
    ``Sigma`` shears the same initial packing, as in the seed (200 initial
    MS packings per ``L``).  Finished runs are skipped on a re-run
    (``*.done.json`` beside their stores); an interrupted run of the same
    configuration resumes from its last checkpoint; an initial packing made
    with other non-shear parameters (:attr:`SHEAR_ONLY_FIELDS` of the scene
    aside) is refused, naming them.  Run in a pool that has stopped early
    (:func:`~contactnet.workflows.parallel.stop_requested`), it starts no
    further ``Sigma`` and returns the rows it has.

    Raises
    ------
    ConfigError
        ``ROOT/initial_ms/`` holds a packing compressed with another
        configuration.

    See Also
    --------
    yield_ms_batch : runs the tasks in parallel.
    contactnet.workflows.parallel.stop_requested : what it checks between its ``Sigma`` runs.
    """
    from ..simulators.lammps import LammpsSimulation, scene
    from ..simulators.lammps.driver import checkpoints, workdir_for

    name = f"yield_ms{task.dim}d"
    root = Path(task.root)
    root.mkdir(parents=True, exist_ok=True)
    initial = root / "initial_ms"
    rows = []
    status0 = None
    for k, sigma in enumerate(task.sigmas):
        if k and stop_requested():      # the batch stopped early (a failure elsewhere): its result is not wanted
            break
        params = dict(task.params, L=task.L, Sigma=float(sigma), seed=task.seed)
        store = root / f"Sigma{sigma:g}.h5"
        done = root / f"Sigma{sigma:g}.done.json"
        record = {"scene": name, "params": params, "steps": task.steps}
        row = _done_row(done, record)
        if row is not None:
            rows.append(dict(row, repeat=task.repeat))
            status0 = status0 or row.get("status_code")
            continue
        cfg = scene(name, **params)
        sim = LammpsSimulation(cfg)
        _check_initial(initial, name, cfg)
        entry = None
        if (initial / "checkpoints.txt").exists():
            kept = [e for e in checkpoints(initial) if e.get("keep")]
            entry = kept[-1] if kept else None
        resume = _resumable(store, workdir_for(store), cfg)
        if entry is not None:
            result = (sim.run(task.steps, store, resume=True, quiet=True) if resume else
                      sim.run(task.steps, store, overwrite=True, quiet=True, start_from=(initial, entry)))
        elif status0 == _STATUS_CODES["no_initial_ms"]:
            row = dict(Sigma=float(sigma), L=task.L, repeat=task.repeat, seed=task.seed, gamma_ms=math.nan,
                       status_code=status0)
            rows.append(row)
            continue
        else:
            result = (sim.run(task.steps, store, resume=True, quiet=True) if resume else
                      sim.run(task.steps, store, overwrite=True, quiet=True))
            kept = [e for e in checkpoints(result.workdir) if e.get("keep")]
            if kept:
                (initial / "restart").mkdir(parents=True, exist_ok=True)
                shutil.copy2(Path(result.workdir) / kept[-1]["file"], initial / kept[-1]["file"])
                _write_json(initial / INITIAL_CONFIG, _compression_config(name, cfg))
                (initial / "checkpoints.txt").write_text(
                    " ".join(f"{key}={value!r}" if isinstance(value, float) else f"{key}={value}"
                             for key, value in kept[-1].items()) + "\n")
        row = dict(Sigma=float(sigma), L=task.L, repeat=task.repeat, seed=task.seed,
                   status_code=_STATUS_CODES.get(result.status, -1))
        row.update(_flat(result.summary))
        status0 = status0 or row["status_code"]
        if not task.keep_workdirs:
            shutil.rmtree(result.workdir, ignore_errors=True)
        _write_done(done, record, row, result.status)
        rows.append(row)
    return rows


def _resumable(store: Path, work: Path, cfg) -> bool:
    """True when ``store`` holds an interrupted run of the scene configuration ``cfg`` with a checkpoint to resume.

    A run of another configuration, or one that left no checkpoint, is
    started afresh by the caller.
    """
    from ..io import SnapshotStore
    from ..simulators.lammps.driver import RUN_FILE, checkpoints

    if not (store.exists() and (work / RUN_FILE).exists() and checkpoints(work)):
        return False
    try:
        with SnapshotStore(store) as st:
            status = st.metadata.get("status")
        record = json.loads((work / RUN_FILE).read_text())
    except (OSError, ValueError, ContactnetError):      # an unreadable store or run file: start afresh
        return False
    return (status in ("interrupted", "running") and record.get("scene") == cfg.name
            and record.get("config") == json.loads(json.dumps(cfg.to_dict())))


def yield_ms_batch(Sigmas, sizes, n_packings: int, outdir, *, dim: int = 3, steps: int = 2_000_000, params=None,
                   seed: int = 0, executor: Executor | None = None, progress=None, keep_workdirs: bool = False):
    """Many initial MS packings per ``L``, each sheared at every ``Sigma``, run in parallel.

    Parameters
    ----------
    Sigmas : sequence of float
        ``tau / p`` values.
    sizes : sequence of int
        ``L`` values.
    n_packings : int
        Initial packings (seeds ``seed .. seed + n_packings - 1``) per ``L``.
    outdir : str or Path
        ``OUTDIR/L<L>/seed<k>/Sigma<S>.h5`` per run.
    dim : {3, 2}
    steps : int
        The most shear steps of each run.
    params : dict, optional
        Further scene parameters (``force_tol``, ``strain_limit``, ...).
    seed : int
    executor : Executor, optional
        Local processes or a Dask cluster; a task is one initial packing
        (its compression, then one LAMMPS process per ``Sigma``).
    progress : callable, optional
        ``progress(1)`` after each initial packing.
    keep_workdirs : bool

    Returns
    -------
    runs : dict of str to numpy.ndarray
        One row per run (``OUTDIR/yield_ms.csv`` and group ``yield_ms/`` of
        ``OUTDIR/yield_ms.h5``): ``Sigma``, ``L``, ``repeat``, ``seed``,
        ``gamma_ms`` (NaN without a new MS packing), ``status_code``
        (:func:`run_lammps_point`), ``final_strain``, ``sigma_ratio``,
        ``eps_x``, ``rho_x``, ...
    statistics : dict
        :func:`gamma_ms_statistics`, also in ``OUTDIR/gamma_ms_statistics.csv``.

    Raises
    ------
    ConfigError
        ``dim`` not 2 or 3, empty lists, invalid parameters (checked before
        anything runs).

    See Also
    --------
    lammps_sweep : the general grid of LAMMPS runs.

    Examples
    --------
    >>> runs, stats = yield_ms_batch([0.1, 0.12], [3, 4], 50, "batch/")        # doctest: +SKIP
    >>> stats["gamma_ms_mean"]                                                  # doctest: +SKIP
    """
    from ..simulators.lammps import scene

    if dim not in (2, 3):
        raise ConfigError(f"dim must be 2 or 3 (got {dim})")
    sigmas = tuple(float(x) for x in Sigmas)
    sizes = [int(L) for L in sizes]
    if not sigmas or not sizes or n_packings < 1:
        raise ConfigError("a yield_ms batch needs at least one Sigma, one L and one packing")
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    tasks = []
    for L in sizes:
        for r in range(int(n_packings)):
            params = dict(params or {})
            for s in sigmas:
                scene(f"yield_ms{dim}d", **dict(params, L=L, Sigma=s, seed=seed + r))
            tasks.append(YieldMSPackingTask(L, r, seed + r, sigmas, dim, params, int(steps),
                                            str(outdir / f"L{L}" / f"seed{seed + r}"), keep_workdirs))
    callback = None if progress is None else (lambda rows: progress(1))
    rows = [row for result in run_tasks(run_yield_ms_packing, tasks, executor or Executor(workers=1),
                                        on_result=callback) for row in result]
    columns = rows_to_columns(rows, first=("Sigma", "L", "repeat", "seed", "gamma_ms", "status_code"))
    write_table(outdir / "yield_ms.h5", columns, group="yield_ms", sources=[t.root for t in tasks])
    write_csv(outdir / "yield_ms.csv", columns)
    stats = gamma_ms_statistics(columns)
    write_csv(outdir / "gamma_ms_statistics.csv", stats)
    return columns, stats
