"""The public driver: :class:`Simulation` runs, writes a store, checkpoints, resumes."""

from __future__ import annotations

import math
import os
import time as _time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from contactnet.errors import ConfigError, FormatError, ValidationError

from .checkpoint import checkpoint_path, read_checkpoint, write_checkpoint
from .config import SimulationConfig
from .initial import InitialState, initial_state, species_counts
from .integrator import MONOLAYER_DEPTH, Engine, EngineState
from .output import snapshot_from_step, timeseries_row

__all__ = ["Simulation", "RunResult", "EVENT_CODES"]

#: Codes of the "events" table: 1 shear jamming (rate <= 0 under stress
#: control), 2 flow resumed, 3 run stopped after ``jamming_time`` jammed.
EVENT_CODES = {1: "jamming", 2: "unjamming", 3: "stopped_jammed"}


@dataclass(frozen=True)
class RunResult:
    """Summary of one :meth:`Simulation.run`.

    Attributes
    ----------
    status : str
        ``"completed"`` (target strain reached), ``"jammed"`` (stress
        control stopped after ``jamming_time`` at a rate <= 0) or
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
    """

    status: str
    strain: float
    time: float
    steps: int
    n_frames: int
    wall_time: float
    events: tuple


class _Progress:
    def __init__(self, target, start, progress, quiet):
        self.target = target
        self.start_strain = start
        self.t0 = _time.monotonic()
        self.callback = progress if callable(progress) else None
        self.bar = None
        self.last = start
        if not quiet and self.callback is None and progress is not False:
            try:
                from tqdm.auto import tqdm
            except ImportError:  # pragma: no cover - tqdm is an optional extra
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=round(target, 6), initial=round(start, 6), unit="strain", mininterval=0.5,
                                bar_format="{l_bar}{bar}| strain {n:.3f}/{total:.3f} [{elapsed}<{remaining}]")

    def update(self, strain, row=None):
        if self.callback is not None:
            elapsed = _time.monotonic() - self.t0
            done = strain - self.start_strain
            left = self.target - strain
            eta = elapsed * left / done if done > 0 else math.inf
            self.callback(strain, self.target, elapsed, eta)
        if self.bar is not None and strain > self.last:
            self.bar.update(min(strain, self.target) - min(self.last, self.target))
            self.last = strain
            if row is not None:
                self.bar.set_postfix(eta_r=f"{row['eta_r']:.3g}", rate=f"{row['rate']:.3g}", refresh=False)

    def close(self):
        if self.bar is not None:
            self.bar.close()


class Simulation:
    """A sheared 2D dense suspension with LF-DEM physics (SPEC.md section 6).

    Parameters
    ----------
    config : SimulationConfig
    initial : InitialState, optional
        Start from this configuration instead of :func:`initial_state`.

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
    (LF-DEM, critical-load model); seed 002 section II A (eqs 2-12);
    D. J. Jeffrey and Y. Onishi, J. Fluid Mech. 139, 261 (1984).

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
        return sim, meta

    @classmethod
    def resume(cls, store_path, strain: float | None = None, **run_options) -> RunResult:
        """Continue the run of ``store_path`` from its last checkpoint.

        Frames and table rows written after the checkpoint are dropped with
        ``SnapshotStore.truncate`` and the trajectory continues exactly as
        if the run had never stopped.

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
            No or unreadable checkpoint.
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
        """Run metadata written to the store (config, units, derived values)."""
        cfg = self.config
        e = self.engine
        n_small, n_large = species_counts(cfg.n_particles, cfg.size_ratio, cfg.small_area_fraction)
        return {
            "engine": "contactnet.simulators.lfdem2d", "config": cfg.to_dict(), "control": cfg.control,
            "units": {"length": "a_s (small radius)",
                      "force": {"critical_load": "F_CL", "electrostatic": "F_0", "none": "F*"}[cfg.repulsion],
                      "stress": "sigma_0 = F*/(6 pi a_s^2)", "rate": "rate_0 = sigma_0/eta_0",
                      "time": "1/rate_0", "stresslets": "F* a_s (2D: sum_i S_i = area * sigma_2D)",
                      "monolayer_depth": MONOLAYER_DEPTH},
            "box": [e.lx, e.ly], "phi": e.phi, "n_small": n_small, "n_large": n_large,
            "kn_engine": e.kn, "kt_engine": e.kt, "einstein_viscosity": e.einstein,
            # time-series stress (sigma_0 units, 3D-equivalent per monolayer depth) =
            # stress_to_sigma0 * contactnet.fabric.stress_tensor(frame) (per area, engine units),
            # plus einstein_viscosity * rate on the xy components; shear_stress is the symmetric xy part
            "stress_to_sigma0": e.stress_factor * e.area,
            "event_codes": {str(k): v for k, v in EVENT_CODES.items()},
        }

    def _checkpoint(self, store, store_path, target):
        store.flush()
        write_checkpoint(checkpoint_path(store_path), self.state, config=self.config.to_dict(),
                         rng_state=self.rng.bit_generator.state, n_frames=self._n_frames,
                         table_rows=self._rows,
                         schedule={"next_frame": self._next_frame, "next_row": self._next_row, "target": target,
                                   "was_jammed": self._was_jammed},
                         radii=self.engine.radii, species=self.species, lx=self.engine.lx, ly=self.engine.ly,
                         solver_state=self.engine.solver.get_state())

    def _run(self, target, store_path, *, resuming, progress=None, quiet=False, checkpoint_seconds=600.0,
             step_callback=None) -> RunResult:
        cfg = self.config
        eng = self.engine
        st = self.state
        if not target > st.strain - 1e-12:
            raise ConfigError(f"target strain {target} is below the current strain {st.strain}")
        store = None
        if store_path is not None:
            from contactnet.io import SnapshotStore

            if resuming:
                if not os.path.exists(store_path):
                    raise FormatError("the store of this checkpoint is missing", store_path)
                store = SnapshotStore(store_path, "a")
                tables = {k: v for k, v in self._rows.items() if k in store.tables()}
                store.truncate(self._n_frames, tables=tables)
            else:
                store = SnapshotStore(store_path, "w")
                store.set_metadata(self.metadata())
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
        # a resumed run re-solves the checkpointed configuration, whose outputs are already written
        skip_outputs = resuming
        try:
            while True:
                data = eng.step(st, advance=False, check_residual=self.check_residual)
                self.last_residual = data.residual
                row = None
                if skip_outputs:
                    skip_outputs = False
                elif ts == 0 or st.strain >= self._next_row * ts - tol:
                    row = timeseries_row(eng, st, data)
                    if store is not None:
                        store.append_row("timeseries", row)
                        self._rows["timeseries"] += 1
                    self._next_row = self._next_row + 1 if ts > 0 else self._next_row
                jammed = bool(cfg.control == "stress" and data.rate <= 0.0)
                if jammed != self._was_jammed:
                    code = 1 if jammed else 2
                    events.append((EVENT_CODES[code], float(st.strain), float(st.time)))
                    if store is not None:
                        store.append_row("events", {"strain": st.strain, "time": st.time, "step": st.step,
                                                    "code": code, "rate": data.rate})
                        self._rows["events"] += 1
                    self._was_jammed = jammed
                if st.strain >= self._next_frame * oi - tol:
                    if store is not None:
                        store.append(snapshot_from_step(eng, st, data, self.species))
                        self._n_frames += 1
                    self._next_frame += 1
                    if store is not None and (self._next_frame % ci == 0 or
                                              _time.monotonic() - last_ckpt > checkpoint_seconds):
                        self._checkpoint(store, store_path, target)
                        last_ckpt = _time.monotonic()
                if step_callback is not None:
                    step_callback(st, data)
                bar.update(st.strain, row)
                if st.strain >= target - tol:
                    break
                if jammed and st.jammed_time > cfg.jamming_time:
                    status = "jammed"
                    events.append((EVENT_CODES[3], float(st.strain), float(st.time)))
                    if store is not None:
                        store.append_row("events", {"strain": st.strain, "time": st.time, "step": st.step,
                                                    "code": 3, "rate": data.rate})
                        self._rows["events"] += 1
                    break
                if cfg.max_steps is not None and steps >= cfg.max_steps:
                    status = "max_steps"
                    break
                limit = min(self._next_frame * oi, self._next_row * ts if ts > 0 else math.inf, target) - st.strain
                if data.rate > 0 and data.rate * data.dt > limit:
                    data.dt = max(limit, 0.0) / data.rate
                eng.advance(st, data)
                steps += 1
            if store is not None:
                store.set_metadata({"status": status, "final_strain": st.strain, "final_time": st.time,
                                    "steps": st.step})
                self._checkpoint(store, store_path, target)
        finally:
            bar.close()
            if store is not None:
                store.close()
        return RunResult(status, float(st.strain), float(st.time), steps, self._n_frames, _time.monotonic() - t0,
                         tuple(events))
