"""Run a scene's deck with LAMMPS and stream what it writes into a :class:`~contactnet.io.SnapshotStore`.

LAMMPS runs as a child process in a work directory beside the store
(``<store>.lammps/``).  While it runs, the driver polls the files the deck
writes (see :mod:`.deck`) and moves each complete piece into the store:

- a frame when its line appears in ``frames.<launch>.txt`` (printed after
  both dump files are closed): the two dumps are read with
  :func:`contactnet.io.read_lammps`, the contacts get their states from the
  friction coefficient of their pair of atom types
  (:func:`contactnet.classify_contacts`), and the virial pressure LAMMPS
  printed beside the frame goes to the table ``lammps_virial``;
- complete lines of ``timeseries.<launch>.txt`` (``fix ave/time``) as rows
  of the table ``timeseries`` (plus ``step`` and ``time``, and the columns a
  scene derives from them);
- ``events`` (stage changes) and checkpoints.

A frame is in the store (and survives a kill) a poll interval after LAMMPS
wrote it; parsing overlaps with the simulation, so the driver adds little
to LAMMPS's own run time (``benchmarks/README.md``, section ``lammps``).
A failing LAMMPS run raises :class:`~contactnet.errors.SimulationError` with
LAMMPS's ``ERROR`` line, after everything complete has been stored.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import subprocess
import time as _time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..._compare import differences
from ..._signals import SignalFlag
from ...contacts import DEFAULT_EPS
from ...errors import ConfigError, ContactnetError, FormatError, SimulationError
from ...io.lammps import NO_MU_WARNING
from ...snapshot import StateProvenance
from .config import SceneConfig
from .deck import CHECKPOINTS, CONTACT_COLUMNS, RESTART_DIR, Deck, frame_path, output_files
from .runtime import LammpsRuntime, find_lammps

__all__ = ["LammpsSimulation", "LammpsRunResult", "workdir_for", "read_key_values", "checkpoints", "format_step_progress"]

RUN_FILE = "run.json"
_KEEP_RESTARTS = 2

#: Seconds the driver waits, when LAMMPS was killed by a signal, for a signal of its own before calling it a failure.
_SIGNAL_WAIT = 1.0


def workdir_for(store) -> Path:
    """The work directory of a store's LAMMPS run: ``<store>.lammps``.

    See Also
    --------
    LammpsSimulation.run : runs LAMMPS there.

    Examples
    --------
    >>> str(workdir_for("runs/a.h5"))
    'runs/a.h5.lammps'
    """
    return Path(os.fspath(store) + ".lammps")


def read_key_values(line: str) -> dict:
    """``key=value`` tokens of a line, numbers converted (``"step=10 kind=x"`` -> ``{"step": 10, "kind": "x"}``).


    See Also
    --------
    checkpoints : the entries of ``checkpoints.txt``.

    Examples
    --------
    >>> read_key_values("step=1000 rate=1e-3 stage=shear")
    {'step': 1000, 'rate': 0.001, 'stage': 'shear'}
    """
    out = {}
    for token in line.split():
        if "=" not in token:
            continue
        key, value = token.split("=", 1)
        try:
            number = float(value)
        except ValueError:
            out[key] = value
            continue
        out[key] = int(number) if number.is_integer() and "." not in value and "e" not in value.lower() else number
    return out


def checkpoints(workdir) -> list:
    """The checkpoints of a run's work directory whose restart files exist (``checkpoints.txt`` entries).

    Returns
    -------
    list of dict
        Oldest first: ``step``, ``file`` (relative to the work directory),
        ``stage`` and the scene's state; ``keep=1`` marks restart files the
        driver never deletes (the ``yield_ms`` scenes' initial MS packing).

    See Also
    --------
    LammpsSimulation.run : ``resume`` and ``start_from`` use them.

    Examples
    --------
    >>> checkpoints("no/such/dir")
    []
    """
    work = Path(workdir)
    entries = [read_key_values(line) for line in _lines(work / CHECKPOINTS)]
    return [e for e in entries if "step" in e and "file" in e and (work / str(e["file"])).is_file()]


@dataclass(frozen=True)
class LammpsRunResult:
    """Summary of one :meth:`LammpsSimulation.run`.

    Attributes
    ----------
    status : str
        ``"completed"`` or the scene's own final status (``"ms"``,
        ``"strain_limit"``, ... for the ``yield_ms`` scenes).
    step : int
        Last LAMMPS step stored.
    n_frames : int
        Frames in the store.
    wall_time : float
        Seconds spent in this call.
    store : str
    workdir : str
    launch : int
        0 for a fresh run, k for the k-th resumed run.
    summary : dict
        The scene's run metadata (e.g. ``gamma_ms``).

    See Also
    --------
    LammpsSimulation.run : returns it.

    Examples
    --------
    >>> r = LammpsRunResult("ms", 1000, 2, 1.5, "a.h5", "a.h5.lammps", 0, {"gamma_ms": 0.1})
    >>> r.summary["gamma_ms"]
    0.1
    """

    status: str
    step: int
    n_frames: int
    wall_time: float
    store: str
    workdir: str
    launch: int
    summary: dict


class _Tail:
    """Complete new lines of a growing text file."""

    def __init__(self, path: Path):
        self.path = path
        self.offset = 0
        self.buffer = b""

    def lines(self):
        try:
            with open(self.path, "rb") as fh:
                fh.seek(self.offset)
                data = fh.read()
        except FileNotFoundError:
            return []
        self.offset += len(data)
        data = self.buffer + data
        cut = data.rfind(b"\n")
        if cut < 0:
            self.buffer = data
            return []
        self.buffer = data[cut + 1:]
        return [line for line in data[:cut].decode(errors="replace").split("\n") if line.strip()]


def format_step_progress(desc: str, step: int, total, elapsed: float, eta: float) -> str:
    """One fixed-width progress line of a LAMMPS run: steps done / asked, elapsed and remaining wall time.

    The line :class:`LammpsSimulation` prints (every 10 s and at the end)
    when its output is not a terminal, in the layout of the LF-DEM engine's
    lines.

    Parameters
    ----------
    desc : str
        The scene's name.
    step : int
        Last step LAMMPS has written.
    total : int or None
        Final step of the run (None: unknown).
    elapsed, eta : float
        Wall seconds spent and expected to remain (``inf``: unknown).

    Returns
    -------
    str

    See Also
    --------
    contactnet.simulators.lfdem2d.format_progress : the LF-DEM engine's line.
    LammpsSimulation.run : prints these lines.

    Examples
    --------
    >>> format_step_progress("bumpy_shear3d", 20000, 200000, 12.0, 108.0)
    'bumpy_shear3d  step      20000 / 200000 ( 10.0 %)  elapsed     12 s  left    108 s'
    """
    left = f"{eta:6.0f} s" if math.isfinite(eta) else "     ? s"
    if total:
        done = f"step {step:10d} / {total} ({100.0 * min(step, total) / total:5.1f} %)"
    else:
        done = f"step {step:10d}"
    return f"{desc}  {done}  elapsed {elapsed:6.0f} s  left {left}"


class _Progress:
    """Progress of a run, as ``contactnet simulate``'s: a tqdm bar on a terminal, else a line on stderr every
    ``line_seconds`` (and at the end); or a user callback."""

    def __init__(self, total, start, progress, quiet, desc, line_seconds=10.0):
        import sys

        self.total = total
        self.start = start
        self.desc = desc
        self.t0 = _time.monotonic()
        self.callback = progress if callable(progress) else None
        self.bar = None
        self.lines = False
        self.step = start
        self.stream = sys.stderr
        self.line_seconds = line_seconds
        self.last_line = self.t0
        if quiet or self.callback is not None or progress is False:
            return
        tqdm = None
        if hasattr(self.stream, "isatty") and self.stream.isatty():
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is an optional extra
                tqdm = None
        if tqdm is not None:
            self.bar = tqdm(total=total, initial=start, unit="step", desc=desc, mininterval=0.5,
                            dynamic_ncols=True, file=self.stream)
        else:
            self.lines = True

    def _eta(self, step):
        elapsed = _time.monotonic() - self.t0
        done = step - self.start
        left = (self.total - step) if self.total else math.nan
        return elapsed, (elapsed * left / done if done > 0 and math.isfinite(left) else math.inf)

    def update(self, step):
        self.step = max(self.step, step)
        if self.callback is not None:
            elapsed, eta = self._eta(step)
            self.callback(step, self.total, elapsed, eta)
        if self.bar is not None:
            target = step if self.total is None else min(step, self.total)
            if target > self.bar.n:
                self.bar.update(target - self.bar.n)     # throttled by tqdm's mininterval
        if self.lines and _time.monotonic() - self.last_line >= self.line_seconds:
            self._line()

    def _line(self):
        elapsed, eta = self._eta(self.step)
        print("contactnet: " + format_step_progress(self.desc, self.step, self.total, elapsed, eta),
              file=self.stream, flush=True)
        self.last_line = _time.monotonic()

    def close(self):
        if self.bar is not None:
            self.bar.close()
        if self.lines:
            self._line()


class _Sigterm(SignalFlag):
    """SIGTERM recorded as a flag while the driver polls LAMMPS (main thread only); :meth:`check` then raises
    ``SystemExit(143)``, so that LAMMPS (in its own session) is stopped and the store marked interrupted
    instead of the driver dying with LAMMPS left running."""

    def __init__(self):
        super().__init__(signal.SIGTERM)

    def check(self):
        if self.received is not None:
            raise SystemExit(128 + int(self.received))


class LammpsSimulation:
    """Run a LAMMPS scene into a :class:`~contactnet.io.SnapshotStore`, with checkpoints and resume.

    Parameters
    ----------
    scene : SceneConfig
        A scene configuration (:func:`contactnet.simulators.lammps.scene`).
    runtime : LammpsRuntime, optional
        Default :func:`find_lammps` (the PyPI wheel, else ``lmp`` on PATH).
    mpi : int
        MPI processes of the LAMMPS run (``mpiexec -n mpi``).

    Raises
    ------
    ConfigError
        ``scene`` is not a scene configuration.

    See Also
    --------
    contactnet.simulators.lammps.scene : build a scene from its name.
    contactnet.simulators.lfdem2d.Simulation : the built-in suspension engine.

    Examples
    --------
    >>> from contactnet.simulators.lammps import scene
    >>> sim = LammpsSimulation(scene("yield_ms2d", L=4, Sigma=0.05))           # doctest: +SKIP
    >>> result = sim.run(200000, store="run.h5", quiet=True)                   # doctest: +SKIP
    >>> result.summary["gamma_ms"]                                             # doctest: +SKIP
    """

    def __init__(self, scene: SceneConfig, *, runtime: LammpsRuntime | None = None, mpi: int = 1):
        if not isinstance(scene, SceneConfig):
            raise ConfigError(f"'scene' must be a LAMMPS scene configuration (got {type(scene).__name__}); use "
                              "contactnet.simulators.lammps.scene(name, **params)")
        self.scene = scene
        self._runtime = runtime
        mpi = int(mpi)
        if mpi < 1:
            raise ConfigError(f"'mpi' must be >= 1 (got {mpi})")
        self.mpi = mpi

    @property
    def runtime(self) -> LammpsRuntime:
        """The LAMMPS installation (found on first use)."""
        if self._runtime is None:
            self._runtime = find_lammps()
        return self._runtime

    # ------------------------------------------------------------------
    def write_deck(self, directory, steps: int) -> Path:
        """Write the deck of a fresh run into ``directory`` without running it.

        Run it with ``lmp -in in.lammps`` (or ``mpiexec -n K lmp -in
        in.lammps``) in that directory; ``contactnet analyze
        'frames/atoms.*.dump' --contacts 'frames/contacts.*.dump' --columns
        MAP`` reads its frames (``README.txt`` in the directory gives MAP).

        Returns
        -------
        pathlib.Path
            The input script.
        """
        deck = self.scene.build_deck(steps)
        path = deck.write(directory)
        (Path(directory) / "README.txt").write_text(_deck_readme(self.scene, deck, steps))
        return path

    def metadata(self, steps: int) -> dict:
        """Run metadata written to the store before LAMMPS starts."""
        rt = self.runtime
        return {"engine": "lammps", "scene": self.scene.name, "config": self.scene.to_dict(), "steps": int(steps),
                "lammps_version": rt.version, "lammps_runtime": rt.describe(), "lammps_kind": rt.kind,
                "lammps_executable": rt.executable, "mpi": self.mpi, "units": self.scene.units(),
                "contact_states": "classify_contacts with the friction coefficient of each pair of atom types",
                "lammps_virial": "table lammps_virial: compute pressure NULL virial at each frame's step "
                                 "(LAMMPS sign: pressure positive; contactnet's stress is -P)"}

    def run(self, steps: int, store, *, resume: bool = False, overwrite: bool = False, workdir=None,
            keep_files: bool = False, progress=None, quiet: bool = False, poll_interval: float = 0.25,
            start_from=None) -> LammpsRunResult:
        """Run the scene for ``steps`` production steps, streaming the output into ``store``.

        Parameters
        ----------
        steps : int
            Steps of the scene's production stage (its shear; for the
            ``yield_ms`` scenes the most steps the shear may take).
        store : str or os.PathLike
            The HDF5 store written.
        resume : bool
            Continue the run of ``store`` from its last LAMMPS restart file
            (frames and rows written after it are dropped first); a store
            that does not exist yet starts afresh.
        overwrite : bool
            Replace an existing store.
        workdir : str or os.PathLike, optional
            Where LAMMPS runs; default ``<store>.lammps``.
        keep_files : bool
            Keep the dump files once they are in the store (default: they
            are deleted; the deck, logs, time-series text and the last two
            restart files stay).
        progress : callable or bool, optional
            ``progress(step, final_step, elapsed_s, eta_s)`` at every poll; by
            default (unless ``quiet``) a tqdm bar on a terminal, else a line
            (:func:`format_step_progress`) on stderr every 10 s and at the
            end; False for none.
        quiet : bool
        poll_interval : float
            Seconds between two looks at the output files.
        start_from : (str or os.PathLike, dict), optional
            ``(workdir, entry)``: start a new run (a new store) from a
            checkpoint of another run's work directory, an entry of its
            ``checkpoints.txt`` (:func:`checkpoints`); the scene may differ
            in the parameters its later stages use, e.g. the ``yield_ms``
            scenes' ``Sigma`` branching from a kept initial MS packing.

        Returns
        -------
        LammpsRunResult

        Raises
        ------
        ConfigError
            An existing store without ``resume``/``overwrite``; ``resume`` on a
            store whose run has no checkpoint or another configuration.
        SimulationError
            LAMMPS failed (its ERROR line and the log are named); everything
            complete before the failure is in the store.
        MissingDependencyError
            No LAMMPS installation.
        """
        from ...io import SnapshotStore

        t0 = _time.monotonic()
        store = Path(store)
        work = Path(workdir) if workdir is not None else workdir_for(store)
        store.parent.mkdir(parents=True, exist_ok=True)
        entry, branch = None, None
        if start_from is not None:
            if store.exists() and not overwrite:
                raise ConfigError(f"{store} exists; use overwrite to replace it with a run started from a checkpoint")
            source, branch = Path(start_from[0]), dict(start_from[1])
            if not (source / str(branch.get("file", ""))).is_file():
                raise ConfigError(f"the checkpoint {branch.get('file')!r} of {source} does not exist")
            launch = 0
        elif resume and store.exists():
            entry, launch = self._resume_point(work, store, steps)
        elif store.exists() and not overwrite:
            raise ConfigError(f"{store} exists; use resume to continue that run or overwrite to replace it")
        else:
            launch = 0
        rt = self.runtime
        deck = self.scene.build_deck(steps, resume=entry or branch, launch=launch)
        if entry is None:
            st = SnapshotStore(store, "w")      # the writer's lock first: a run still writing it keeps its files
            try:
                if work.exists():
                    shutil.rmtree(work)
                (work / RESTART_DIR).mkdir(parents=True)
                if branch is not None:
                    shutil.copy2(source / str(branch["file"]), work / str(branch["file"]))
            except BaseException:
                st.close()
                raise
        else:
            st = SnapshotStore(store, "a")
        status, summary, ingest, late = "failed", {}, None, None
        bar = _Progress(deck.plan.final_step, deck.plan.start_step, progress, quiet, self.scene.name)
        try:
            if entry is None:
                st.set_metadata(dict(self.metadata(steps), status="running", workdir=str(work)))
                if branch is not None:
                    st.set_metadata({"started_from": {"workdir": str(source.resolve()), "checkpoint": branch}})
            else:
                _truncate_after(st, int(entry["step"]))
                st.set_metadata({"status": "running", "steps": int(steps), "launch": launch,
                                 "resumed_from_step": int(entry["step"])})
                _remove_frames_after(work, int(entry["step"]))
            deck.write(work)
            _dump_json(work / RUN_FILE, {"scene": self.scene.name, "config": _jsonable(self.scene.to_dict()),
                                         "steps": int(steps), "launch": launch, "store": str(store.resolve())})
            ingest = _Ingest(self.scene, deck, work, st, keep_files, entry or branch)
            log = work / f"log.{launch}.lammps"
            cmd = rt.command(deck.script, mpi=self.mpi, log=log.name, extra=("-screen", "none"))
            # the handler is in place before LAMMPS starts: a SIGTERM meanwhile still stops it (its own session)
            with open(work / f"screen.{launch}.txt", "wb") as screen, _Sigterm() as term:
                proc = subprocess.Popen(cmd, cwd=work, env=rt.environment(), stdout=screen,
                                        stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)
                try:
                    while proc.poll() is None:
                        term.check()
                        _time.sleep(poll_interval)
                        ingest.poll()
                        bar.update(ingest.last_step)
                        if ingest.failed is not None:
                            _stop(proc)
                    if proc.returncode < 0:
                        # LAMMPS killed by a signal: one sent to every process of the job (a batch system's time
                        # limit) reaches the driver too, maybe a moment later; then it is an interruption
                        deadline = _time.monotonic() + _SIGNAL_WAIT
                        while term.received is None and _time.monotonic() < deadline:
                            _time.sleep(0.02)
                    if proc.returncode != 0:
                        term.check()
                except BaseException:
                    _stop(proc)
                    raise
                late = term.received            # arrived as LAMMPS finished: the run completes, then stops
            ingest.poll()
            bar.update(ingest.last_step)
            if proc.returncode != 0 or ingest.failed is not None:
                raise SimulationError(_failure_message(work, log, proc.returncode, ingest.failed))
            summary = dict(self.scene.summarize(ingest.events, st))
            status = summary.pop("status", "completed")
            st.set_metadata(dict(summary, status=status, final_step=ingest.last_step, launch=launch,
                                 wall_time=_time.monotonic() - t0))
        except BaseException as exc:
            status = "interrupted" if isinstance(exc, (KeyboardInterrupt, SystemExit)) else "failed"
            _safe_metadata(st, {"status": status, "final_step": None if ingest is None else ingest.last_step})
            raise
        finally:
            bar.close()
            n_frames = len(st) if not st.closed else 0
            st.close()
        result = LammpsRunResult(status, ingest.last_step, n_frames, _time.monotonic() - t0, str(store), str(work),
                                 launch, summary)
        if late is not None:        # the run is complete and stored; a sweep or batch must still stop here
            raise SystemExit(128 + int(late))
        return result

    # ------------------------------------------------------------------
    def _resume_point(self, work: Path, store: Path, steps):
        run_file = work / RUN_FILE
        if not run_file.exists():
            raise ConfigError(f"{store} has no LAMMPS work directory ({work}) to resume from; use overwrite to "
                              "start afresh")
        record = json.loads(run_file.read_text())
        now = _jsonable(self.scene.to_dict())
        if record.get("scene") != self.scene.name or record.get("config") != now:
            what = (f"scene {record.get('scene')!r}" if record.get("scene") != self.scene.name
                    else "; ".join(differences(record.get("config") or {}, now)))
            raise ConfigError(f"the run of {store} was made with another configuration: {what}; resume it with the "
                              f"same scene parameters (--set KEY=VALUE) or use overwrite")
        entries = checkpoints(work)
        if not entries:
            raise ConfigError(f"the run of {store} wrote no checkpoint yet ({work / CHECKPOINTS}); use overwrite to "
                              "start afresh")
        from ...io import SnapshotStore

        with SnapshotStore(store) as st:
            stored = st.metadata.get(STORED_CHECKPOINT)
        if stored is not None:                  # later checkpoints have outputs the store never received
            held = [e for e in entries if int(e["step"]) <= int(stored) and (work / str(e.get("file"))).is_file()]
            if not held:
                raise ConfigError(f"{store} holds the run up to its checkpoint at step {int(stored)}, whose restart "
                                  f"file is gone from {work}; a resume from a later one would leave a gap in the "
                                  "store; use overwrite to start afresh")
            entries = held
        return entries[-1], int(record.get("launch", 0)) + 1


#: Store metadata key: step of the last checkpoint whose frames and rows are all in the store.
STORED_CHECKPOINT = "stored_checkpoint_step"


def _jsonable(d):
    return json.loads(json.dumps(d))


def _lines(path: Path):
    try:
        return [line for line in path.read_text().splitlines() if line.strip()]
    except FileNotFoundError:
        return []


def _dump_json(path: Path, data):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True))
    os.replace(tmp, path)


def _stop(proc):
    """Terminate LAMMPS (and mpiexec's ranks): SIGTERM to its session, SIGKILL after 10 s."""
    if proc.poll() is not None:
        return
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except (ProcessLookupError, PermissionError):
        proc.terminate()
    try:
        proc.wait(10)
    except subprocess.TimeoutExpired:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            proc.kill()
        proc.wait()


def _safe_metadata(st, values):
    try:
        if not st.closed:
            st.set_metadata(values)
    except ContactnetError:  # pragma: no cover - the store itself is broken; keep the first error
        pass


def _failure_message(work: Path, log: Path, code, failed) -> str:
    if failed is not None:
        return f"reading the output of LAMMPS in {work} failed: {failed}"
    error, last = None, ""
    for path in (log, log.with_name(log.name.replace("log.", "screen.").replace(".lammps", ".txt"))):
        for line in _lines(path):
            if error is None and "ERROR" in line:
                error = line.strip()
            if error is not None and (line.startswith("Last command") or line.startswith("Last input line")):
                last = f" ({line.strip()})"
                break
        if error is not None:
            break
    if error is None and code is not None and code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        what = (f"LAMMPS was killed by {name} (not sent to this driver: an out-of-memory kill, or a kill of "
                f"LAMMPS alone)")
    else:
        what = error or f"LAMMPS exited with status {code} without an ERROR line"
    return f"LAMMPS failed: {what}{last}; deck and log in {work} ({log.name})"


def _truncate_after(st, step: int):
    """Drop frames and table rows written after LAMMPS step ``step`` (a checkpoint)."""
    keep_frames = 0
    for k in range(len(st)):
        info = st.frame_info(k)
        if info.get("timestep") is not None and int(info["timestep"]) <= step:
            keep_frames = k + 1
        else:
            break
    tables = {}
    for name in st.tables():
        cols = st.table(name)
        if "step" in cols:
            tables[name] = int(np.searchsorted(np.asarray(cols["step"]), step, side="right"))
    st.truncate(keep_frames, tables=tables)


def _remove_frames_after(work: Path, step: int):
    for path in (work / "frames").glob("*.dump"):
        try:
            if int(path.name.split(".")[1]) > step:
                path.unlink()
        except (ValueError, IndexError):
            continue


class _Ingest:
    """Moves the complete outputs of a running deck into the store."""

    def __init__(self, scene, deck: Deck, work: Path, store, keep_files: bool, entry):
        self.scene = scene
        self.plan = deck.plan
        self.work = work
        self.store = store
        self.keep = keep_files
        names = output_files(deck.launch)
        self.frames = _Tail(work / names["frames"])
        self.series = _Tail(work / names["timeseries"])
        self.events_tail = _Tail(work / names["events"])
        self.checkpoints = _Tail(work / CHECKPOINTS)
        self.checkpoints.offset = (work / CHECKPOINTS).stat().st_size if (work / CHECKPOINTS).exists() else 0
        self.last_step = self.plan.start_step
        self.failed = None
        self.state = scene.series_state(entry)
        self.events = _previous_events(store, scene) or scene.resume_events(entry)
        self.seen_frames = set()
        self.dt = self.plan.timestep

    def poll(self):
        if self.failed is not None:
            return
        try:
            # checkpoint lines first: LAMMPS writes a checkpoint's line after the frame and the rows up to its
            # step, so the ones read now are fully in the store once the other files are read below
            done = self.checkpoints.lines()
            for line in self.series.lines():
                if not line.startswith("#"):
                    self._row(line)
            for line in self.frames.lines():
                self._frame(line)
            for line in self.events_tail.lines():
                self._event(line)
            for line in done:
                self._checkpoint(line)
        except (ContactnetError, OSError, ValueError) as exc:
            self.failed = exc

    def _row(self, line):
        values = line.split()
        names = self.plan.timeseries
        if len(values) != len(names) + 1:
            raise FormatError(f"a time-series row has {len(values)} values; expected step and {len(names)} columns "
                              f"({', '.join(names)})", str(self.series.path))
        step = int(float(values[0]))
        row = {"step": step, "time": step * self.dt}
        row.update({name: float(v) for name, v in zip(names, values[1:])})
        row = self.scene.derive_row(row, self.state, self.plan)
        self.store.append_row("timeseries", row)
        self.last_step = max(self.last_step, step)

    def _frame(self, line):
        from ...io import read_lammps

        values = line.split()
        names = self.plan.frame_values
        if len(values) != len(names) + 1:
            raise FormatError(f"a frame line has {len(values)} values; expected step and {', '.join(names)}",
                              str(self.frames.path))
        step = int(values[0])
        if step in self.seen_frames:
            return
        info = dict(zip(names, (float(v) for v in values[1:])))
        atoms = self.work / frame_path("atoms", step)
        contacts = self.work / frame_path("contacts", step)
        with warnings.catch_warnings():
            # read without mu on purpose: _with_states classifies with each pair of atom types' own mu
            warnings.filterwarnings("ignore", message=re.escape(NO_MU_WARNING), category=UserWarning)
            snaps = list(read_lammps(atoms, contacts, CONTACT_COLUMNS, dim=self.plan.dim, strict=True))
        if len(snaps) != 1:
            raise FormatError(f"expected one frame, found {len(snaps)}", str(atoms))
        snap = _with_states(snaps[0], self.plan)
        changes = {"time": info.get("time", step * self.dt)}
        if "strain" in info:
            changes["strain"] = info["strain"]
        snap = snap.replace(**changes)
        k = self.store.append(snap)
        row = {"step": step, "frame": k}
        row.update({name: value for name, value in info.items() if name not in ("time", "strain")})
        self.store.append_row("lammps_virial", row)
        self.seen_frames.add(step)
        self.last_step = max(self.last_step, step)
        if not self.keep:
            for path in (atoms, contacts):
                path.unlink(missing_ok=True)

    def _event(self, line):
        event = read_key_values(line)
        self.events.append(event)
        codes = self.scene.EVENT_CODES
        row = {k: float(v) for k, v in event.items() if isinstance(v, (int, float))}
        row["code"] = float(codes.get(event.get("event"), -1))
        self.store.append_row("events", row)
        self.store.flush()

    def _checkpoint(self, line):
        entry = read_key_values(line)
        if "file" not in entry:
            return
        entries = [read_key_values(x) for x in _lines(self.work / CHECKPOINTS)]
        # only checkpoints up to this one, whose outputs the store holds: LAMMPS may be far ahead of the driver,
        # and the newest of these is where a resume restarts from
        upto = int(entry["step"]) if "step" in entry else None
        files = [e["file"] for e in entries if e.get("file") and not e.get("keep")
                 and (upto is None or int(e.get("step", upto + 1)) <= upto)]
        for old in files[:-_KEEP_RESTARTS]:
            (self.work / old).unlink(missing_ok=True)
        if "step" in entry:
            # the last checkpoint whose outputs are all in the store: where a resume restarts from, even when
            # LAMMPS went on after the driver died (a kill, a lost session) and wrote later checkpoints
            self.store.set_metadata({STORED_CHECKPOINT: int(entry["step"])})
        self.store.flush()


def _previous_events(store, scene) -> list:
    """Events of the launches before this one, from the store's ``events`` table (a resumed run's summary needs them)."""
    if "events" not in store.tables():
        return []
    names = {code: name for name, code in scene.EVENT_CODES.items()}
    table = store.table("events")
    out = []
    for k in range(len(table.get("code", []))):
        event = {key: _number(col[k]) for key, col in table.items() if np.isfinite(col[k])}
        event["event"] = names.get(int(table["code"][k]), "unknown")
        out.append(event)
    return out


def _number(x):
    x = float(x)
    return int(x) if x.is_integer() else x


def _with_states(snap, plan):
    """Contact states from the friction coefficient of each contact's pair of atom types."""
    from ...contacts import classify_contacts

    c = snap.contacts
    if c is None or len(c) == 0:
        return snap
    if "type" in snap.properties:
        types = np.asarray(snap.properties["type"], dtype=np.int64)
    elif snap.species is not None:
        types = np.asarray(snap.species, dtype=np.int64) + 1
    else:
        types = np.ones(snap.n_particles, dtype=np.int64)
    ti, tj = types[c.i], types[c.j]
    mus = np.array([plan.friction_of(int(a), int(b)) for a, b in zip(ti, tj)]) if plan.friction else \
        np.full(len(c), plan.default_friction)
    state = np.empty(len(c), dtype=np.int64)
    for mu in np.unique(mus):
        sel = np.flatnonzero(mus == mu)
        sub = classify_contacts(c.select(sel), float(mu), _STATE_EPS)
        state[sel] = sub.state
    return snap.replace(contacts=c.with_states(state, _state_provenance(plan)))


#: Relative tolerance of the driver's Coulomb test: the package's one default (LAMMPS caps |f_t| at
#: mu |f_n| to round-off; the dumps carry 10 significant digits).
_STATE_EPS = DEFAULT_EPS


def _state_provenance(plan) -> StateProvenance:
    """The provenance the driver gives the states of a scene's stored contacts.

    The states are the run's own (``origin="source"``): LAMMPS's Coulomb test
    ``|f_t| >= mu |f_n|`` applied with the friction coefficient of each
    contact's pair of atom types, so a later analysis keeps them;
    ``mu`` is that of the flowing grains (atom types 1-1), and ``detail``
    lists every pair's.

    Parameters
    ----------
    plan : OutputPlan
        The deck's output plan (its ``friction`` and ``default_friction``).

    Returns
    -------
    StateProvenance

    See Also
    --------
    contactnet.resolve_contact_states : keeps source states, and does not warn for a later ``mu`` equal to this one.
    OutputPlan.friction_of : the friction coefficient of a pair of atom types.

    Examples
    --------
    >>> from contactnet.simulators.lammps.deck import OutputPlan
    >>> plan = OutputPlan(3, 1e-3, ("a",), ("time",), friction=((1, 1, 0.3),), default_friction=0.0)
    >>> p = _state_provenance(plan)
    >>> p.origin, p.law, p.mu
    ('source', 'coulomb', 0.3)
    """
    pairs = ", ".join(f"types {a}-{b}: mu = {mu:g}" for a, b, mu in plan.friction)
    detail = ("contactnet LAMMPS driver: Coulomb test with each pair of atom types' friction coefficient ("
              + (pairs + f", other pairs: mu = {plan.default_friction:g}" if pairs else
                 f"every pair: mu = {plan.default_friction:g}") + ")")
    return StateProvenance("source", law="coulomb", mu=float(plan.friction_of(1, 1)), eps=_STATE_EPS, detail=detail)


def _deck_readme(scene, deck: Deck, steps) -> str:
    cols = ",".join(f"{k}={v[0]}:{v[1]}" if isinstance(v, tuple) else f"{k}={v}" for k, v in CONTACT_COLUMNS.items())
    return f"""\
contactnet LAMMPS deck: scene {scene.name}, {steps} production steps
configuration: {json.dumps(scene.to_dict(), sort_keys=True)}

Run it here:     lmp -in {deck.script}          (or: mpiexec -n K lmp -in {deck.script})
Frames:          frames/atoms.<step>.dump and frames/contacts.<step>.dump
Time series:     timeseries.0.txt (fix ave/time; columns: step {' '.join(deck.plan.timeseries)})
Analyse:         contactnet analyze 'frames/atoms.*.dump' --contacts 'frames/contacts.*.dump' \\
                     --columns '{cols}' --mu {deck.plan.friction[0][2] if deck.plan.friction else deck.plan.default_friction}
Restart files:   {RESTART_DIR}/ (checkpoints.txt lists them)
"""
