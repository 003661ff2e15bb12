"""Run many small tasks: serially, on a local process pool, or on a Dask distributed cluster.

Every task is a picklable ``(function, argument)`` pair whose argument is
small (a file path and a frame selection) and whose result is small (a list
of flat dicts).  Tasks are drawn *lazily* from their iterable and at most
``max_pending`` are in flight at once, so a run over 10^4 files never holds
more than ``max_pending`` files' worth of work: each worker reads one frame
at a time of the one file it is given, and only rows come back.

Results are yielded in task order whatever the completion order, so a
parallel run gives the same table, row for row, as the serial run.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import time
import warnings
from collections import deque

from .._signals import signal_handlers
from ..errors import ConfigError, require

__all__ = ["run_tasks", "default_workers", "Executor", "check_scheduler_address", "stop_requested", "MAX_WORKERS",
           "TERM_GRACE"]

#: Largest ``--workers`` accepted at all (more is a typo, not a machine); above the cores it is capped.
MAX_WORKERS = 4096

#: Address schemes of Dask's communication layer.
_DASK_SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")

#: Seconds to wait for a Dask scheduler before giving up with a one-line error.
CONNECT_TIMEOUT = 10

#: Seconds the pool's running tasks get to stop on their own once the parent is interrupted or terminated,
#: before the parent sends SIGTERM to their workers (and SIGKILL ``TERM_GRACE + 15`` seconds after that).
TERM_GRACE = 10.0


def check_scheduler_address(address) -> str:
    """``address`` when it is a Dask scheduler address ``SCHEME://HOST:PORT`` (else a ConfigError saying why).

    Checked before anything connects, so a typo fails at once instead of
    after the Dask client's connection retries.

    Parameters
    ----------
    address : str
        e.g. ``"tcp://10.0.0.5:8786"``; a bare ``HOST:PORT`` means ``tcp://HOST:PORT``.

    Returns
    -------
    str
        The address with its scheme.

    Raises
    ------
    ConfigError
        No host, no port, a port outside 1..65535, an unknown scheme, or spaces.

    See Also
    --------
    Executor

    Examples
    --------
    >>> check_scheduler_address("10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    """
    from urllib.parse import urlsplit

    text = str(address).strip()
    example = "e.g. --scheduler tcp://10.0.0.5:8786 (the address a 'dask scheduler' prints)"
    if not text or any(c.isspace() for c in text):
        raise ConfigError(f"--scheduler {address!r} is not a scheduler address: {example}")
    if "://" not in text:
        text = "tcp://" + text
    parts = urlsplit(text)
    if parts.scheme not in _DASK_SCHEMES:
        raise ConfigError(f"--scheduler {address!r}: unknown scheme {parts.scheme!r} (one of "
                          f"{', '.join(_DASK_SCHEMES)}); {example}")
    if parts.scheme == "inproc":
        return text
    try:
        port = parts.port
    except ValueError:
        port = -1
    if not parts.hostname or port is None or not 0 < port < 65536 or parts.path not in ("", "/"):
        raise ConfigError(f"--scheduler {address!r} needs a host and a port: {example}")
    return text


def default_workers() -> int:
    """Cores usable by this process (``os.sched_getaffinity`` where available).

    See Also
    --------
    Executor
    """
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # pragma: no cover - not Linux
        return max(os.cpu_count() or 1, 1)


class Executor:
    """Where tasks run: ``Executor(workers=N)`` or ``Executor(scheduler="tcp://host:port")``.

    Parameters
    ----------
    workers : int, optional
        Local processes; ``1`` runs in this process (no pickling), ``None``
        uses every core.
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler; excludes
        ``workers``.
    max_pending : int, optional
        Tasks in flight at once (default twice the number of workers); the
        memory bound of a run.

    Raises
    ------
    ConfigError
        Both ``workers`` and ``scheduler``, or ``workers < 1``.

    See Also
    --------
    run_tasks
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None, max_pending: int | None = None):
        if workers is not None and scheduler is not None:
            raise ConfigError("give either --workers (local processes) or --scheduler (a Dask cluster), not both")
        if workers is not None and (isinstance(workers, bool) or int(workers) != workers or workers < 1):
            raise ConfigError(f"--workers must be a whole number >= 1 (got {workers})")
        if workers is not None and workers > MAX_WORKERS:
            raise ConfigError(f"--workers {workers} is more processes than any machine this runs on can use (at most "
                              f"{MAX_WORKERS}; this one has {default_workers()} core(s)); use --scheduler for a "
                              f"cluster")
        if scheduler is not None:
            scheduler = check_scheduler_address(scheduler)
        if max_pending is not None and max_pending < 1:
            raise ConfigError(f"max_pending must be >= 1 (got {max_pending})")
        self.scheduler = scheduler
        cap = max(default_workers(), 2)      # two processes stay possible on one core (a parallel run tested)
        if workers is not None and workers > cap:
            warnings.warn(f"--workers {workers} exceeds the {default_workers()} core(s) this process may use: "
                          f"running {cap} worker process(es)", UserWarning, stacklevel=2)
            workers = cap
        if workers is not None:
            workers = int(workers)
        self.workers = workers if workers is not None or scheduler is not None else default_workers()
        self.max_pending = max_pending
        self._pool = None

    def __enter__(self):
        """Keep one process pool alive for several runs (``with Executor(workers=4) as ex: ...``)."""
        if self.kind == "processes" and self._pool is None:
            self._pool = _new_pool(self.workers)
        return self

    def __exit__(self, *exc):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    @property
    def kind(self) -> str:
        """``"serial"``, ``"processes"`` or ``"dask"``."""
        if self.scheduler is not None:
            return "dask"
        return "serial" if self.workers == 1 else "processes"

    def __repr__(self):
        where = self.scheduler if self.kind == "dask" else f"{self.workers} worker(s)"
        return f"Executor({self.kind}, {where})"


def run_tasks(function, arguments, executor: Executor | None = None, *, on_result=None):
    """Apply ``function`` to each argument, yielding results in argument order.

    Parameters
    ----------
    function : callable
        A module-level (picklable) function of one argument.
    arguments : iterable
        Consumed lazily: at most ``executor.max_pending`` arguments are drawn
        ahead of the results already yielded.
    executor : Executor, optional
        Default: serial.
    on_result : callable, optional
        ``on_result(result)`` called as each task completes (progress bars).

    Yields
    ------
    object
        ``function(argument)`` for each argument, in order.

    Raises
    ------
    Exception
        The first exception raised by a task, re-raised here (remaining
        tasks are cancelled).
    SystemExit
        With status 143 when the process running a local pool receives
        SIGTERM (a batch system's time limit, ``kill``).

    See Also
    --------
    Executor : where tasks run
    stop_requested : tells a running task that the pool has stopped early
    contactnet.workflows.analyze_inputs : uses it

    Notes
    -----
    When a local process pool stops early (a task failed, Ctrl-C, SIGTERM),
    no task of this call that has not started yet starts, including those
    already handed to a worker's queue; this holds for a shared pool
    (``with Executor(...)``) too.  Interrupted or terminated, the tasks still
    running get ``TERM_GRACE`` seconds (a constant of this module) to stop
    on their own: a signal sent to the whole process group reached them too;
    the engine checkpoints, the LAMMPS driver stops LAMMPS and marks its
    store interrupted.  Then their workers get SIGTERM, and SIGKILL
    ``TERM_GRACE + 15`` seconds later.  After a task failed, the others
    still running finish; a task of several long steps can call
    :func:`stop_requested` between them and end early.

    Examples
    --------
    >>> list(run_tasks(abs, [-1, 2, -3]))
    [1, 2, 3]
    """
    executor = executor or Executor(workers=1)
    if executor.kind == "serial":
        for arg in arguments:
            result = function(arg)
            if on_result is not None:
                on_result(result)
            yield result
        return
    if executor.kind == "processes":
        yield from _run_pool(function, arguments, executor, on_result)
    else:
        yield from _run_dask(function, arguments, executor, on_result)


def _bounded(submit, wait_one, arguments, max_pending, on_result):
    """Shared bookkeeping: submit lazily, keep at most max_pending in flight, yield in order."""
    it = iter(arguments)
    pending = deque()        # futures in submission order
    done = {}
    exhausted = False
    while True:
        while not exhausted and len(pending) < max_pending:
            try:
                arg = next(it)
            except StopIteration:
                exhausted = True
                break
            pending.append(submit(arg))
        if not pending:
            return
        head = pending[0]
        if head not in done:
            for fut, result in wait_one(pending, done):
                done[fut] = result
                if on_result is not None:
                    on_result(result)
            continue
        pending.popleft()
        yield done.pop(head)


def _new_pool(workers):
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    # spawn: numba and h5py are not fork-safe once threads exist in the parent
    return ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"))


def _sigint_ignored():
    """SIGINT ignored in this (main) thread for the duration: pool workers spawned meanwhile inherit it.

    Ctrl-C reaches every process of the terminal's process group; an idle or
    starting worker would die with a traceback of its own.  Workers that
    ignore SIGINT leave the interrupt to the parent (one line, exit 130) and
    to the task running in them (the engine installs its own handler while it
    steps, checkpoints, and returns KeyboardInterrupt as the task's result).
    """
    import signal

    return signal_handlers(signal.SIG_IGN, signal.SIGINT)


def _sigterm_raises(received):
    """SIGTERM raises ``SystemExit(143)`` in this (main) thread for the duration, instead of killing it.

    A pool's parent killed outright leaves its workers running the tasks
    already queued to them, with nobody left to collect the results.  As an
    exception, SIGTERM instead reaches :func:`_run_pool`'s clean-up, which
    cancels what has not started and stops what has
    (:func:`_stop_workers`).  The signal is also appended to ``received``:
    it may arrive while the consumer of the results runs, and the pool's
    generator then only sees GeneratorExit.
    """
    import signal

    def handler(signum, frame):
        received.append(signum)
        raise SystemExit(128 + signum)

    return signal_handlers(handler, signal.SIGTERM)


#: The stop file of the pool whose task this process is running (set by :class:`_UnlessStopped` in a worker).
_STOP_FILE = None


def stop_requested() -> bool:
    """True when the local process pool running this task has stopped early, so the task should stop too.

    A task of :func:`run_tasks` that runs several long steps in a row (a
    packing sheared at several ``Sigma``, one LAMMPS run each) checks this
    between its steps.  Once the pool's parent stops early (another task
    failed, or the parent was interrupted or terminated), the rest of the
    task's work would only be waited for and thrown away.  What the task
    has finished is kept by the task itself (its ``done.json`` records).

    Returns
    -------
    bool
        False outside a pool worker, in a Dask worker (Dask cancels its own
        tasks), and while the pool runs on.

    See Also
    --------
    contactnet.workflows.run_tasks : runs the tasks; its pool sets what this reads.
    contactnet.workflows.lammps_runs.run_yield_ms_packing : checks it between its ``Sigma`` runs.

    Examples
    --------
    >>> from contactnet.workflows.parallel import stop_requested
    >>> stop_requested()                # not in a pool
    False
    """
    return _STOP_FILE is not None and os.path.exists(_STOP_FILE)


class _UnlessStopped:
    """``function(argument)`` in a pool worker, unless the parent has stopped the pool (``stop`` exists): then None.

    A process pool hands a task to a worker's queue before the worker is
    free, and such a task is no longer cancellable.  Once the parent stops
    (a task failed, or it was interrupted or terminated), a task already
    queued must not start: a LAMMPS run would begin just to be stopped, or
    outlive the pool.  While ``function`` runs, :func:`stop_requested`
    tells it whether the stop file has appeared.
    """

    def __init__(self, function, stop):
        self.function = function
        self.stop = stop

    def __call__(self, argument):
        global _STOP_FILE
        if os.path.exists(self.stop):
            return None
        _STOP_FILE = self.stop              # for stop_requested() in the task
        try:
            return self.function(argument)
        finally:
            _STOP_FILE = None


def _stop_workers(workers, running, grace):
    """Stop the tasks still ``running`` in the pool processes ``workers`` once their parent is interrupted.

    The tasks first get ``grace`` seconds to stop on their own (a SIGTERM to
    the whole process group has reached them too: the engine checkpoints,
    the LAMMPS driver stops LAMMPS and marks its store interrupted).  Workers
    still busy then get SIGTERM themselves, as if it had been sent to the
    group, and ``grace + 15`` seconds more (longer than the LAMMPS driver
    waits for LAMMPS) before they are killed.
    """
    from concurrent.futures import wait

    running = [f for f in running if not f.done()]
    if running:
        _, running = wait(running, timeout=grace)
    workers = [p for p in workers if p.is_alive()]
    if not running or not workers:
        return
    for proc in workers:
        proc.terminate()
    # until the tasks are done or their workers gone (a shared pool's workers outlive their tasks; a pool being
    # shut down may mark its futures done only later); the LAMMPS driver itself gives LAMMPS 10 s before SIGKILL
    deadline = time.monotonic() + grace + 15.0
    while time.monotonic() < deadline:
        if all(f.done() for f in running) or not any(p.is_alive() for p in workers):
            return
        time.sleep(0.05)
    for proc in workers:
        if proc.is_alive():
            proc.kill()
            proc.join(1.0)


def _run_pool(function, arguments, executor, on_result):
    import atexit
    import shutil
    import tempfile
    from concurrent.futures import FIRST_COMPLETED, wait

    own = executor._pool is None
    workers = executor.workers
    if own:     # never more processes than tasks: draw up to `workers` arguments first
        it = iter(arguments)
        first = list(itertools.islice(it, workers))
        if not first:
            return
        workers = len(first)
        arguments = itertools.chain(first, it)
    max_pending = executor.max_pending or 2 * workers
    pool = _new_pool(workers) if own else executor._pool
    flags = tempfile.mkdtemp(prefix="contactnet-pool-")
    task = _UnlessStopped(function, os.path.join(flags, "stop"))
    submitted = deque()
    signalled = []

    def submit(arg):
        while submitted and submitted[0].done():
            submitted.popleft()
        with _sigint_ignored():         # workers started by this submit inherit SIG_IGN
            fut = pool.submit(task, arg)
        submitted.append(fut)
        return fut

    def wait_one(pending, done):
        todo = [f for f in pending if f not in done]
        finished, _ = wait(todo, return_when=FIRST_COMPLETED)
        return [(f, f.result()) for f in finished]

    try:
        with _sigterm_raises(signalled):
            yield from _bounded(submit, wait_one, arguments, max_pending, on_result)
    except BaseException as exc:
        with contextlib.suppress(OSError):      # no queued task of this call may start from now on
            open(task.stop, "w").close()
        processes = list((getattr(pool, "_processes", None) or {}).values())   # shutdown forgets them
        if own:
            pool.shutdown(wait=False, cancel_futures=True)
        else:                                   # a shared pool (``with Executor(...)``) stays its owner's
            for fut in submitted:
                fut.cancel()
        if signalled or isinstance(exc, (SystemExit, KeyboardInterrupt)):    # stop the running tasks too
            with contextlib.suppress(BaseException):
                _stop_workers(processes, submitted, TERM_GRACE)
        atexit.register(shutil.rmtree, flags, True)       # after the interpreter has joined the workers
        flags = None
        own = False
        raise
    finally:
        if own:
            pool.shutdown(wait=True)
        if flags is not None:
            shutil.rmtree(flags, ignore_errors=True)


def _run_dask(function, arguments, executor, on_result):
    distributed = require("distributed", "--scheduler (Dask distributed)", "dask")
    try:
        client = distributed.Client(executor.scheduler, set_as_default=False, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(f"cannot connect to the Dask scheduler at {executor.scheduler} within {CONNECT_TIMEOUT} s "
                          f"({' '.join(str(exc).split()) or type(exc).__name__}); is 'dask scheduler' running "
                          f"there?") from None
    try:
        n_workers = max(len(client.scheduler_info().get("workers", {})), 1)
        max_pending = executor.max_pending or 2 * n_workers

        def submit(arg):
            return client.submit(function, arg, pure=False)

        def wait_one(pending, done):
            todo = [f for f in pending if f not in done]
            finished = distributed.wait(todo, return_when="FIRST_COMPLETED").done
            out = []
            for f in finished:
                out.append((f, f.result()))
                f.release()
            return out

        with client.as_current():
            yield from _bounded(submit, wait_one, arguments, max_pending, on_result)
    finally:
        client.close()
