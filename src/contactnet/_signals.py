"""Signal handlers installed for the duration of a block, in one place.

The engine (SIGINT/SIGTERM: checkpoint, then exit), the LAMMPS driver
(SIGTERM: stop LAMMPS, mark the store interrupted) and the process pool
(SIGINT ignored while workers start) each hold a handler only while their
loop runs (:func:`signal_handlers`); the engine and the driver record the
signal as a flag their loop checks (:class:`SignalFlag`).  Python lets only
the main thread install handlers, and an
embedded interpreter may refuse them; both cases leave the process's handlers
as they are.
"""

from __future__ import annotations

import contextlib
import signal
import threading

__all__ = ["signal_handlers", "SignalFlag"]


@contextlib.contextmanager
def signal_handlers(handler, *signals):
    """Install ``handler`` for ``signals`` while the block runs; restore the previous handlers after it.

    Parameters
    ----------
    handler : callable or signal.Handlers
        A Python signal handler ``f(signum, frame)``, ``signal.SIG_IGN`` or
        ``signal.SIG_DFL``.
    *signals : int
        The signal numbers.

    Yields
    ------
    bool
        True when the handler was installed for at least one signal (main
        thread), False when none was (another thread, or an interpreter that
        refuses handlers).

    See Also
    --------
    signal.signal : the standard library call it wraps.

    Notes
    -----
    A previous handler that was not set from Python (``signal.signal``
    returned None) is restored as ``SIG_DFL``.

    Examples
    --------
    >>> import signal
    >>> before = signal.getsignal(signal.SIGTERM)
    >>> with signal_handlers(signal.SIG_IGN, signal.SIGTERM) as installed:
    ...     installed, signal.getsignal(signal.SIGTERM) is signal.SIG_IGN
    (True, True)
    >>> signal.getsignal(signal.SIGTERM) is before
    True
    """
    old = {}
    if threading.current_thread() is threading.main_thread():
        for sig in signals:
            try:
                old[sig] = signal.signal(sig, handler)
            except (ValueError, OSError):  # pragma: no cover - embedded interpreters
                pass
    try:
        yield bool(old)
    finally:
        for sig, previous in old.items():
            signal.signal(sig, signal.SIG_DFL if previous is None else previous)


class SignalFlag:
    """Record a signal as a flag while a block runs, so that a loop can stop cleanly at its next check.

    Parameters
    ----------
    *signals : int
        The signal numbers to catch.
    second : type of BaseException, optional
        Raised by the handler when a signal arrives while one is already
        recorded (stop at once); None: the later signal is recorded too.

    Attributes
    ----------
    received : int or None
        The signal number received, None before any.

    See Also
    --------
    signal_handlers : installs the handler for the block (main thread only).

    Examples
    --------
    >>> import os, signal
    >>> with SignalFlag(signal.SIGUSR1) as flag:
    ...     os.kill(os.getpid(), signal.SIGUSR1)
    >>> flag.received == signal.SIGUSR1
    True
    """

    def __init__(self, *signals, second=None):
        self.signals = signals
        self.second = second
        self.received = None
        self._block = None

    def _handler(self, signum, frame):
        if self.received is not None and self.second is not None:
            raise self.second
        self.received = signum

    def __enter__(self):
        self._block = signal_handlers(self._handler, *self.signals)
        self._block.__enter__()
        return self

    def __exit__(self, *exc):
        return self._block.__exit__(*exc)
