"""The public driver: :class:`Simulation` runs, writes a store, checkpoints, resumes."""

from __future__ import annotations

import contextlib
import math
import os
import time as _time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from contactnet.errors import ConfigError, FormatError, ValidationError

from ..._signals import SignalFlag
from .checkpoint import checkpoint_path, read_checkpoint, write_checkpoint
from .config import SimulationConfig
from .initial import InitialState, initial_state, species_counts
from .integrator import MONOLAYER_DEPTH, SOLVENT_VISCOSITY, Engine, EngineState
from .output import (FORCE_UNITS, TIMESERIES_COLUMNS, TIMESERIES_DESCRIPTIONS, snapshot_from_step, state_provenance,
                     stress_units, timeseries_row, timeseries_units)

__all__ = ["Simulation", "RunResult", "EVENT_CODES", "format_progress"]

#: Codes of the "events" table: 1 shear jamming (rate <= 0 under stress
#: control, once per stall), 2 flow resumed (the strain advanced by
#: ``jamming_strain`` beyond the stall), 3 run stopped jammed (no advance by
#: ``jamming_strain`` in ``jamming_time`` or ``jamming_steps``).
EVENT_CODES = {1: "jamming", 2: "unjamming", 3: "stopped_jammed"}


@dataclass(frozen=True)
class RunResult:
    """Summary of one :meth:`Simulation.run`.

    Attributes
    ----------
    status : str
        ``"completed"`` (target strain reached), ``"jammed"`` (stress
        control made no progress, see :meth:`Simulation.run`) or
        ``"max_steps"``.
    strain, time : float
        Where the run stopped.
    steps : int
        Steps done by this call.
    n_frames : int
        Frames in the store (0 without a store).
    wall_time : float
        Seconds spent in this call.
    events : tuple of (str, float, float)
        ``(kind, strain, time)`` of every event of this call.

    See Also
    --------
    Simulation.run, Simulation.resume : return it.
    EVENT_CODES : the kinds of events.
    """

    status: str
    strain: float
    time: float
    steps: int
    n_frames: int
    wall_time: float
    events: tuple


def format_progress(strain: float, target: float, elapsed: float, eta: float, rate: float | None = None,
                    eta_r: float | None = None) -> str:
    """One fixed-width progress line: strain done / asked, rate and ``eta_r``
    to 4 significant digits, elapsed and remaining wall time.

    Parameters
    ----------
    strain, target : float
        Strain reached and strain asked for.
    elapsed, eta : float
        Wall seconds spent and expected to remain (``inf``: unknown).
    rate, eta_r : float, optional
        Current shear rate (``rate_0``) and relative viscosity.

    Returns
    -------
    str

    See Also
    --------
    Simulation.run : prints these lines when its output is not a terminal.

    Examples
    --------
    >>> format_progress(0.32500717438661, 2.0, 12.0, 61.8, rate=0.0123456, eta_r=81.0004)
    'strain    0.3250 / 2 ( 16.3 %)  rate  1.235e-02  eta_r     81.00  elapsed     12 s  left     62 s'
    """
    pct = 100.0 * strain / target if target > 0 else 100.0
    left = f"{eta:6.0f} s" if math.isfinite(eta) else "     ? s"
    line = f"strain {strain:#9.4g} / {target:.4g} ({pct:5.1f} %)"
    if rate is not None:
        line += f"  rate {rate:10.3e}"
    if eta_r is not None:
        line += f"  eta_r {eta_r:#9.4g}" if math.isfinite(eta_r) else "  eta_r       inf"
    return line + f"  elapsed {elapsed:6.0f} s  left {left}"


class _Progress:
    """Progress of a run: a tqdm bar on a terminal, else a line on stderr every
    ``line_seconds`` (and at the end); or a user callback."""

    def __init__(self, target, start, progress, quiet, line_seconds=10.0):
        import sys

        self.target = target
        self.start_strain = start
        self.t0 = _time.monotonic()
        self.callback = progress if callable(progress) else None
        self.bar = None
        self.lines = False
        self.last = start
        self.last_line = self.t0
        self.line_seconds = line_seconds
        self.row = None
        self.stream = sys.stderr
        if quiet or self.callback is not None or progress is False:
            return
        tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        tqdm = None
        if tty:
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is an optional extra
                tqdm = None
        if tqdm is not None:
            self.bar = tqdm(total=round(target, 6), initial=round(start, 6), unit="strain", mininterval=0.5,
                            file=self.stream, bar_format="{l_bar}{bar}| strain {n:#9.4g}/{total:.4g} "
                                                         "[{elapsed}<{remaining}]{postfix}")
        else:
            self.lines = True

    def _eta(self, strain):
        elapsed = _time.monotonic() - self.t0
        done = strain - self.start_strain
        return elapsed, (elapsed * (self.target - strain) / done if done > 0 else math.inf)

    def update(self, strain, row=None):
        if row is not None:
            self.row = row
        if self.callback is not None:
            elapsed, eta = self._eta(strain)
            self.callback(strain, self.target, elapsed, eta)
        if self.bar is not None and strain > self.last:
            self.bar.update(min(strain, self.target) - min(self.last, self.target))
            self.last = strain
            if row is not None:
                self.bar.set_postfix_str(f"rate {row['rate']:10.3e} eta_r {row['eta_r']:#9.4g}", refresh=False)
        if self.lines and _time.monotonic() - self.last_line >= self.line_seconds:
            self._line(strain)

    def _line(self, strain):
        elapsed, eta = self._eta(strain)
        rate = None if self.row is None else self.row["rate"]
        eta_r = None if self.row is None else self.row["eta_r"]
        print("contactnet: " + format_progress(strain, self.target, elapsed, eta, rate, eta_r), file=self.stream,
              flush=True)
        self.last_line = _time.monotonic()

    def close(self, strain=None):
        if self.bar is not None:
            self.bar.close()
        if self.lines and strain is not None:
            self._line(strain)


def _one_blas_thread():
    """BLAS pinned to one thread while a run steps, restored afterwards.

    The fronts of the engine's factorisation are small (tens to a few hundred
    dofs up to N ~ 10^4), where a threaded BLAS adds only synchronisation:
    measured at N = 500 on the shared 2-core machine (load ~15), 71 ms per
    step with OpenBLAS's default 2 threads against 6.0 ms with one.  Uses
    threadpoolctl when it is installed (the BLAS libraries loaded by then:
    SciPy's, which the Cholesky kernels call); without it, a no-op (set
    ``OPENBLAS_NUM_THREADS=1``).
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl comes with the usual scientific stack
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api="blas")


class _Signals(SignalFlag):
    """SIGINT / SIGTERM recorded as a flag while a run is inside its step loop
    (main thread only), so that the run checkpoints before it exits; a second
    signal stops at once (KeyboardInterrupt)."""

    def __init__(self):
        import signal

        super().__init__(signal.SIGINT, signal.SIGTERM, second=KeyboardInterrupt)

    def reraise(self):
        """Exit as the signal would have: KeyboardInterrupt for SIGINT, SystemExit(128 + n) otherwise."""
        import signal

        if self.received == signal.SIGINT:
            raise KeyboardInterrupt
        raise SystemExit(128 + int(self.received))


class Simulation:
    """A sheared 2D dense suspension with LF-DEM physics.

    Parameters
    ----------
    config : SimulationConfig
    initial : InitialState, optional
        Start from this configuration instead of :func:`initial_state`.

    Raises
    ------
    ConfigError
        ``config`` is not a :class:`SimulationConfig`.

    See Also
    --------
    SimulationConfig : the parameters.
    Engine : one step of the dynamics.
    contactnet.io.SnapshotStore : what :meth:`run` writes.
    contactnet.workflows.simulate.run_simulation : TOML run files, the CLI's ``simulate``.

    Examples
    --------
    >>> import tempfile, os
    >>> cfg = SimulationConfig(64, 0.7, rate=1.0, output_interval=0.01)
    >>> path = os.path.join(tempfile.mkdtemp(), "run.h5")
    >>> result = Simulation(cfg).run(0.02, store=path, quiet=True)
    >>> result.status, result.n_frames
    ('completed', 3)

    References
    ----------
    R. Mari, R. Seto, J. F. Morris, M. M. Denn, J. Rheol. 58, 1693 (2014)
    (LF-DEM, critical-load model); "Contact network structures and rigidity
    development in two-dimensional bidisperse suspensions", J. Rheol. (2026),
    doi:10.1122/8.0001127, section II A, eqs. 2-12 (the 2D monolayer model);
    D. J. Jeffrey and Y. Onishi, J. Fluid Mech. 139, 261 (1984); D. J.
    Jeffrey, Phys. Fluids A 4, 16 (1992).

    Notes
    -----
    Cost per step: O(N) for the pair search, forces and assembly, plus a
    sparse factorisation of the (3N x 3N) resistance matrix (close to linear
    in N for the 2D contact graph); see ``benchmarks/README.md``.
    """

    def __init__(self, config: SimulationConfig, initial: InitialState | None = None):
        if not isinstance(config, SimulationConfig):
            raise ConfigError(f"'config' must be a SimulationConfig (got {type(config).__name__}); "
                              "use SimulationConfig.from_dict for a dict")
        self.config = config
        self.rng = np.random.default_rng(config.seed)
        if initial is None:
            initial = initial_state(config, self.rng)
        self.initial = initial
        self.species = np.asarray(initial.species, dtype=np.int64)
        self.engine = Engine(config, initial.radii, initial.lx, initial.ly)
        self.state = EngineState(np.array(initial.positions, dtype=np.float64))
        self._next_frame = 0
        self._next_row = 0
        self._n_frames = 0
        self._rows = {"timeseries": 0, "events": 0}
        self._was_jammed = False
        self._jam_strain = 0.0
        self._outputs_written = False
        self.check_residual = False
        self.last_residual = 0.0

    # ------------------------------------------------------------------
    @classmethod
    def _from_checkpoint(cls, path):
        state, meta, arrays = read_checkpoint(path)
        config = SimulationConfig.from_dict(meta["config"])
        init = InitialState(state.positions.copy(), arrays["radii"], arrays["species"], meta["lx"], meta["ly"],
                            float(np.sum(np.pi * arrays["radii"] ** 2) / (meta["lx"] * meta["ly"])), float("nan"))
        sim = cls(config, initial=init)
        sim.state = state
        try:
            sim.engine.solver.set_state(arrays["solver"])
        except (ValidationError, KeyError, ValueError) as exc:
            raise FormatError(f"the checkpoint's solver state is unusable ({exc})", path) from None
        sim.rng.bit_generator.state = meta["rng_state"]
        sim._next_frame = int(meta["schedule"]["next_frame"])
        sim._next_row = int(meta["schedule"]["next_row"])
        sim._n_frames = int(meta["n_frames"])
        sim._rows = dict(meta["table_rows"])
        sim._was_jammed = bool(meta["schedule"]["was_jammed"])
        sim._jam_strain = float(meta["schedule"].get("jam_strain", 0.0))
        sim._outputs_written = bool(meta["schedule"].get("outputs_written", True))
        return sim, meta

    @classmethod
    def resume(cls, store_path, strain: float | None = None, **run_options) -> RunResult:
        """Continue the run of ``store_path`` from its last checkpoint.

        The trajectory continues exactly (bit for bit) as if the run had
        never stopped: the checkpoint holds every state the future depends on
        (positions, contact stretches in key order, strain, time, step, the
        jamming test's reference, the force-balance solver's reusable
        analysis as the next step finds it, the output schedule).  Frames
        and table rows that the store already holds beyond the checkpoint
        are kept, never deleted: the resumed run recomputes them (the same
        values) and appends only what comes after them.

        Parameters
        ----------
        store_path : str or os.PathLike
        strain : float, optional
            Total strain to reach (default: the target of the interrupted run).
        **run_options
            Passed to :meth:`run` (``progress``, ``quiet``, ...).

        Returns
        -------
        RunResult

        Raises
        ------
        FormatError
            No or unreadable checkpoint, or a store that does not match it.

        See Also
        --------
        run : ``run(strain, store, resume=True)`` does the same for a known config.
        contactnet.simulators.lfdem2d.checkpoint_path : the checkpoint's file name.
        """
        sim, meta = cls._from_checkpoint(checkpoint_path(store_path))
        target = float(meta["schedule"]["target"]) if strain is None else float(strain)
        return sim._run(target, os.fspath(store_path), resuming=True, **run_options)

    def run(self, strain: float, store=None, *, resume: bool = False, progress: Callable | bool | None = None,
            quiet: bool = False, checkpoint_seconds: float = 600.0,
            step_callback: Callable | None = None) -> RunResult:
        """Shear until the accumulated strain reaches ``strain``.

        Parameters
        ----------
        strain : float
            Total strain at which to stop (> current strain).
        store : str or os.PathLike, optional
            HDF5 :class:`contactnet.io.SnapshotStore` to write: a snapshot
            every ``config.output_interval`` of strain, a "timeseries" row
            every ``config.timeseries_interval`` (0: every step), an
            "events" table, run metadata, and a checkpoint
            ``<store>.checkpoint.npz`` every ``config.checkpoint_interval``
            (and at least every ``checkpoint_seconds`` of wall time).
        resume : bool
            When ``store`` has a checkpoint, continue from it (see
            :meth:`resume`); otherwise start afresh.
        progress : callable or bool, optional
            ``progress(strain_done, strain_target, elapsed_s, eta_s)`` called
            every step; default a tqdm bar (strain done / asked, ETA) unless
            ``quiet``; ``False`` for none.
        quiet : bool
            No progress bar.
        checkpoint_seconds : float
            Wall-clock bound between checkpoints.
        step_callback : callable, optional
            ``step_callback(state, data)`` with the :class:`EngineState` and
            :class:`StepData` of every step (before the move).

        Returns
        -------
        RunResult

        Raises
        ------
        ConfigError
            ``resume=True`` on a store whose checkpoint has another config.
        KeyboardInterrupt, SystemExit
            After SIGINT (KeyboardInterrupt) or SIGTERM (``SystemExit(143)``)
            received during the run: a checkpoint of the current state is
            written first (the store's status is "interrupted"), so
            :meth:`resume` loses no work.

        See Also
        --------
        resume : continue a stopped run.
        metadata : the run metadata written to the store.
        contactnet.simulators.lfdem2d.output.timeseries_row : the time-series columns.
        contactnet.simulators.lfdem2d.output.snapshot_from_step : the frames.

        Notes
        -----
        Stress control stops with status ``"jammed"`` (and an event of code
        3) when the strain has not advanced by ``config.jamming_strain`` in
        ``config.jamming_time`` or in ``config.jamming_steps`` steps; jamming
        and unjamming events are recorded once per stall (a stall ends when
        the strain has advanced ``jamming_strain`` beyond where it began).
        Without a terminal (and without ``progress``/``quiet``) a fixed-width
        progress line (:func:`format_progress`) goes to stderr every 10 s.
        A checkpoint of the initial state is written before the first step.
        """
        if resume and store is not None and os.path.exists(checkpoint_path(store)):
            sim, meta = self._from_checkpoint(checkpoint_path(store))
            if sim.config != self.config:
                raise ConfigError(f"the checkpoint of {os.fspath(store)} was written with another configuration; "
                                  "resume with Simulation.resume(store) or use the same SimulationConfig")
            self.__dict__.update(sim.__dict__)
            return self._run(float(strain), os.fspath(store), resuming=True, progress=progress, quiet=quiet,
                             checkpoint_seconds=checkpoint_seconds, step_callback=step_callback)
        return self._run(float(strain), None if store is None else os.fspath(store), resuming=False,
                         progress=progress, quiet=quiet, checkpoint_seconds=checkpoint_seconds,
                         step_callback=step_callback)

    # ------------------------------------------------------------------
    def metadata(self) -> dict:
        """Run metadata written to the store (config, units, conventions, derived values).

        Returns
        -------
        dict
            JSON-serialisable: ``config`` (:meth:`SimulationConfig.to_dict`),
            ``units`` (of lengths, forces, stresses, rates, times),
            ``timeseries_columns`` (units and description of every
            "timeseries" column: :func:`.output.timeseries_units`,
            :data:`.output.TIMESERIES_DESCRIPTIONS`), ``stress_units`` (the
            frames' :attr:`contactnet.Snapshot.stress_units`),
            ``state_provenance`` (the frames' contact-state provenance, as
            :meth:`contactnet.StateProvenance.as_dict`), the box, phi, the
            species counts, the stiffnesses in engine units and the stress
            normalisation (``stress_definition = "lfdem_area"``,
            ``stress_to_sigma0``, ``solvent_viscosity``).

        See Also
        --------
        contactnet.io.SnapshotStore.metadata : where it is stored.
        """
        cfg = self.config
        e = self.engine
        n_small, n_large = species_counts(cfg.n_particles, cfg.size_ratio, cfg.small_area_fraction)
        sigma = stress_units(cfg)
        units = timeseries_units(cfg)
        return {
            "engine": "contactnet.simulators.lfdem2d", "config": cfg.to_dict(), "control": cfg.control,
            "units": {"length": "a_s (small radius)", "force": FORCE_UNITS[cfg.repulsion], "stress": sigma,
                      "eta_r": "sigma_xy / (eta_0 rate), LF-DEM's viscosity (1 = solvent)",
                      "rate": "rate_0 = sigma_0/eta_0", "time": "1/rate_0",
                      "stresslets": "F* a_s (2D: 6 pi sum_i S_i / area = sigma without the solvent, in sigma_0)",
                      "monolayer_depth": MONOLAYER_DEPTH},
            "timeseries_columns": {name: {"units": units[name], "description": TIMESERIES_DESCRIPTIONS[name]}
                                   for name in TIMESERIES_COLUMNS},
            "stress_units": sigma,
            "state_provenance": state_provenance(cfg).as_dict(),
            "stress_definition": "lfdem_area",
            "box": [e.lx, e.ly], "phi": e.phi, "n_small": n_small, "n_large": n_large,
            "kn_engine": e.kn, "kt_engine": e.kt, "solvent_viscosity": SOLVENT_VISCOSITY,
            # time-series stress (sigma_0 units) = stress_to_sigma0 * (sum of a frame's stresslets) / area,
            # plus solvent_viscosity * rate on the xy components; dividing by monolayer_depth gives the
            # per-volume form of a monolayer 2 a_s deep (what versions before 0.3 reported, with 1 + 2.5 phi)
            "stress_to_sigma0": e.stress_factor * e.area,
            "event_codes": {str(k): v for k, v in EVENT_CODES.items()},
        }

    def _checkpoint(self, store, store_path, target, solver_state):
        if store is not None:
            store.flush()
        write_checkpoint(checkpoint_path(store_path), self.state, config=self.config.to_dict(),
                         rng_state=self.rng.bit_generator.state, n_frames=self._n_frames,
                         table_rows=self._rows,
                         schedule={"next_frame": self._next_frame, "next_row": self._next_row, "target": target,
                                   "was_jammed": self._was_jammed, "jam_strain": self._jam_strain,
                                   "outputs_written": self._outputs_written},
                         radii=self.engine.radii, species=self.species, lx=self.engine.lx, ly=self.engine.ly,
                         solver_state=solver_state)

    def _run(self, target, store_path, *, resuming, progress=None, quiet=False, checkpoint_seconds=600.0,
             step_callback=None) -> RunResult:
        cfg = self.config
        eng = self.engine
        st = self.state
        if not target > st.strain - 1e-12:
            raise ConfigError(f"target strain {target} is below the current strain {st.strain}")
        store = None
        # what the store already holds beyond the checkpoint (kept; the resumed run skips re-writing it)
        present = {"frames": 0, "timeseries": 0, "events": 0}
        if store_path is not None:
            from contactnet.io import SnapshotStore

            if resuming:
                if not os.path.exists(store_path):
                    raise FormatError("the store of this checkpoint is missing", store_path)
                store = SnapshotStore(store_path, "a")
                present["frames"] = len(store)
                for name in ("timeseries", "events"):
                    if name in store.tables():
                        cols = store.table(name)
                        present[name] = len(next(iter(cols.values()))) if cols else 0
                if present["frames"] < self._n_frames or any(present[k] < v for k, v in self._rows.items()):
                    store.close()
                    raise FormatError(f"the store holds fewer frames/rows ({present}) than its checkpoint "
                                      f"records ({self._n_frames} frames, {self._rows}); it was not written by "
                                      "this checkpoint's run", store_path)
                store.set_metadata({"status": "running"})
            else:
                store = SnapshotStore(store_path, "w")
                store.set_metadata(self.metadata())
                store.set_metadata({"status": "running"})
                # a run killed before its first periodic checkpoint can resume from here
                self._outputs_written = False
                self._checkpoint(store, store_path, target, eng.solver.get_state())
        oi = cfg.output_interval
        ts = cfg.timeseries_interval
        ci = max(1, int(round(cfg.checkpoint_interval / oi)))
        tol = 1e-9 * min(oi, ts if ts > 0 else oi)
        bar = _Progress(target, st.strain, progress, quiet)
        t0 = _time.monotonic()
        last_ckpt = t0
        steps = 0
        events = []
        status = "completed"
        stress_control = cfg.control == "stress"

        def emit(kind, payload):
            """Append a row or frame unless the store already holds it (resumed run)."""
            if kind == "frames":
                index = self._n_frames
                self._n_frames += 1
                if store is not None and index >= present["frames"]:
                    store.append(payload())
            else:
                index = self._rows[kind]
                self._rows[kind] += 1
                if store is not None and index >= present[kind]:
                    store.append_row(kind, payload)

        def event(code, rate):
            events.append((EVENT_CODES[code], float(st.strain), float(st.time)))
            emit("events", {"strain": st.strain, "time": st.time, "step": st.step, "code": code, "rate": rate})

        # a resumed run re-solves the checkpointed configuration, whose outputs may already be written
        skip_outputs = resuming and self._outputs_written
        signals = _Signals()
        try:
            with _one_blas_thread(), signals:
                while True:
                    data = eng.step(st, advance=False, check_residual=self.check_residual)
                    solver_state = eng.solver_state_before
                    self.last_residual = data.residual
                    row = None
                    ckpt_due = False
                    if skip_outputs:
                        skip_outputs = False
                    else:
                        if ts == 0 or st.strain >= self._next_row * ts - tol:
                            row = timeseries_row(eng, st, data)
                            emit("timeseries", row)
                            self._next_row = self._next_row + 1 if ts > 0 else self._next_row
                        if stress_control:
                            if data.rate <= 0.0 and not self._was_jammed:
                                self._was_jammed = True
                                self._jam_strain = st.strain
                                event(1, data.rate)
                            elif self._was_jammed and data.rate > 0.0 and \
                                    st.strain >= self._jam_strain + cfg.jamming_strain:
                                self._was_jammed = False
                                event(2, data.rate)
                        if st.strain >= self._next_frame * oi - tol:
                            emit("frames", lambda: snapshot_from_step(eng, st, data, self.species))
                            self._next_frame += 1
                            ckpt_due = store is not None and (self._next_frame % ci == 0 or
                                                              _time.monotonic() - last_ckpt > checkpoint_seconds)
                    self._outputs_written = True
                    if step_callback is not None:
                        step_callback(st, data)
                    bar.update(st.strain, row)
                    if ckpt_due or (signals.received is not None and store is not None):
                        self._checkpoint(store, store_path, target, solver_state)
                        last_ckpt = _time.monotonic()
                    if signals.received is not None:
                        status = "interrupted"
                        break
                    if st.strain >= target - tol:
                        break
                    if stress_control:
                        if st.strain >= st.progress_strain + cfg.jamming_strain:
                            st.progress_strain, st.progress_time, st.progress_step = st.strain, st.time, st.step
                        elif (st.time - st.progress_time > cfg.jamming_time or
                              st.step - st.progress_step >= cfg.jamming_steps):
                            status = "jammed"
                            event(3, data.rate)
                            break
                    if cfg.max_steps is not None and steps >= cfg.max_steps:
                        status = "max_steps"
                        break
                    limit = min(self._next_frame * oi, self._next_row * ts if ts > 0 else math.inf, target) \
                        - st.strain
                    if data.rate > 0 and data.rate * data.dt > limit:
                        data.dt = max(limit, 0.0) / data.rate
                    eng.move(st, data)
                    steps += 1
                if store is not None:
                    store.set_metadata({"status": status, "final_strain": st.strain, "final_time": st.time,
                                        "steps": st.step})
                    if status != "interrupted":
                        self._checkpoint(store, store_path, target, solver_state)
        finally:
            bar.close(st.strain)
            if store is not None:
                store.close()
        if status == "interrupted":
            signals.reraise()
        return RunResult(status, float(st.strain), float(st.time), steps, self._n_frames, _time.monotonic() - t0,
                         tuple(events))
