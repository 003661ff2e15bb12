"""The one helper that holds signal handlers for a block (engine, LAMMPS driver, process pool)."""

import os
import signal
import threading

import pytest

from contactnet._signals import SignalFlag, signal_handlers


def test_handler_receives_the_signal_and_the_previous_handler_comes_back():
    got = []
    before = signal.getsignal(signal.SIGUSR1)
    with signal_handlers(lambda signum, frame: got.append(signum), signal.SIGUSR1, signal.SIGUSR2) as installed:
        assert installed
        os.kill(os.getpid(), signal.SIGUSR1)
        os.kill(os.getpid(), signal.SIGUSR2)
    assert got == [signal.SIGUSR1, signal.SIGUSR2]
    assert signal.getsignal(signal.SIGUSR1) is before


def test_restored_when_the_block_raises():
    before = signal.getsignal(signal.SIGUSR1)

    def handler(signum, frame):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        with signal_handlers(handler, signal.SIGUSR1):
            os.kill(os.getpid(), signal.SIGUSR1)
    assert signal.getsignal(signal.SIGUSR1) is before


def test_other_threads_install_nothing():
    before = signal.getsignal(signal.SIGUSR1)
    seen = {}

    def worker():
        with signal_handlers(signal.SIG_IGN, signal.SIGUSR1) as installed:
            seen["installed"] = installed
            seen["handler"] = signal.getsignal(signal.SIGUSR1)

    t = threading.Thread(target=worker)
    t.start()
    t.join()
    assert seen == {"installed": False, "handler": before}


def test_flag_records_the_signal_and_a_second_one_stops_at_once():
    before = signal.getsignal(signal.SIGUSR1)
    with SignalFlag(signal.SIGUSR1, signal.SIGUSR2) as flag:
        os.kill(os.getpid(), signal.SIGUSR2)
        os.kill(os.getpid(), signal.SIGUSR1)           # no `second`: recorded as well
    assert flag.received == signal.SIGUSR1 and signal.getsignal(signal.SIGUSR1) is before
    with pytest.raises(KeyboardInterrupt):
        with SignalFlag(signal.SIGUSR1, second=KeyboardInterrupt) as flag:
            os.kill(os.getpid(), signal.SIGUSR1)
            assert flag.received == signal.SIGUSR1
            os.kill(os.getpid(), signal.SIGUSR1)
    assert signal.getsignal(signal.SIGUSR1) is before
