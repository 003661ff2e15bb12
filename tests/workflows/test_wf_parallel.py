"""Executors: order, laziness (the memory bound), process pool and Dask give the serial table exactly."""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np
import pytest
from workflow_inputs import write_store

from contactnet.errors import ConfigError, FormatError
from contactnet.workflows import AnalysisOptions, Executor, analyze_inputs, expand_inputs, run_tasks
from contactnet.workflows.batch import plan_tasks

OPTIONS = AnalysisOptions(analyses=("network", "fabric", "stress"))


class Ledger:
    """An argument generator that records how far ahead of the consumer it has been drawn."""

    def __init__(self, n):
        self.n = n
        self.drawn = 0
        self.yielded = 0
        self.max_ahead = 0

    def arguments(self):
        for k in range(self.n):
            self.drawn += 1
            self.max_ahead = max(self.max_ahead, self.drawn - self.yielded)
            yield -k


def _consume(ledger, executor):
    out = []
    for r in run_tasks(abs, ledger.arguments(), executor):
        ledger.yielded += 1
        out.append(r)
    return out


def test_serial_is_lazy_one_ahead():
    ledger = Ledger(20)
    assert _consume(ledger, Executor(workers=1)) == list(range(20))
    assert ledger.max_ahead == 1


def test_process_pool_keeps_order_and_bound():
    ledger = Ledger(12)
    assert _consume(ledger, Executor(workers=2, max_pending=3)) == list(range(12))
    assert ledger.max_ahead <= 3


def test_executor_arguments():
    with pytest.raises(ConfigError, match="not both"):
        Executor(workers=2, scheduler="tcp://127.0.0.1:1")
    with pytest.raises(ConfigError):
        Executor(workers=0)
    assert Executor(workers=1).kind == "serial" and Executor(scheduler="tcp://x:1").kind == "dask"
    with pytest.raises(ConfigError, match="more processes than"):
        Executor(workers=100000)
    with pytest.raises(ConfigError, match="whole number"):
        Executor(workers=2.5)
    for bad in ("not a url", "tcp://127.0.0.1", "tcp://h:0", "tcp://h:70000", "http://h:1", "tcp://h:1/x", ""):
        with pytest.raises(ConfigError, match="--scheduler"):
            Executor(scheduler=bad)
    assert Executor(scheduler="10.0.0.5:8786").scheduler == "tcp://10.0.0.5:8786"


def test_plan_splits_one_file_over_workers(store_path):
    specs = expand_inputs([str(store_path)])
    tasks = list(plan_tasks(specs, OPTIONS, None, n_workers=3))
    assert [(t.source, t.selection.start, t.selection.step) for t in tasks] == [(0, 0, 3), (0, 1, 3), (0, 2, 3)]
    assert len(list(plan_tasks(specs * 4, OPTIONS, None, n_workers=3))) == 4


def _same(a, b):
    assert list(a.columns) == list(b.columns)
    for key in a.columns:
        np.testing.assert_array_equal(a.columns[key], b.columns[key], err_msg=key)
    assert a.sources == b.sources


@pytest.fixture(scope="module")
def three_stores(tmp_path_factory):
    d = tmp_path_factory.mktemp("stores")
    return [str(write_store(d / f"run{k}.h5", n_frames=3, seed=10 * k)) for k in range(3)]


def test_processes_equal_serial(three_stores):
    specs = expand_inputs(three_stores)
    serial = analyze_inputs(specs, OPTIONS)
    assert serial.summary["n_frames"] == 9
    assert serial.columns["source"].tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2]
    # two files over two processes; the second file's frames interleaved over both workers by plan_tasks
    with Executor(workers=2) as pool:                       # one pool for both runs
        _same(analyze_inputs(specs[:2], OPTIONS), analyze_inputs(specs[:2], OPTIONS, executor=pool))
        split = analyze_inputs(specs[2:], OPTIONS, executor=pool)
        # a worker's error comes back to the driver with the file named
        bad = Path(three_stores[0]).with_name("junk.dump")
        bad.write_text("ITEM: TIMESTEP\nnot-a-number\n")
        with pytest.raises(FormatError, match="junk.dump"):
            analyze_inputs(specs[:1] + expand_inputs([str(bad)]), AnalysisOptions(contact_tol=0.01),
                           executor=pool)
    np.testing.assert_array_equal(split.columns["frame"], [0, 1, 2])
    np.testing.assert_array_equal(split.columns["z_mean"], serial.columns["z_mean"][6:])


def test_dask_cluster_on_loopback_equals_serial(three_stores, tmp_path):
    distributed = pytest.importorskip("distributed")
    specs = expand_inputs(three_stores)
    serial = analyze_inputs(specs, OPTIONS)           # compiles the kernels into the on-disk cache first
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, silence_logs=40) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        result = analyze_inputs(specs, OPTIONS, executor=Executor(scheduler=cluster.scheduler_address))
        _same(serial, result)
        assert result.summary == serial.summary
        # the command line on the same cluster
        from contactnet.cli import main
        from contactnet.workflows import read_table

        out = tmp_path / "dask.h5"
        assert main(["-q", "analyze", *three_stores, "-o", str(out), "--analyses", "network,fabric,stress",
                     "--scheduler", cluster.scheduler_address]) == 0
        columns, sources = read_table(out)
        assert sources == serial.sources
        for key, value in serial.columns.items():
            np.testing.assert_array_equal(columns[key], value, err_msg=key)


# --- a pool whose parent is terminated ----------------------------------------------------------------------------
def _alive(pid):
    """True while process ``pid`` exists and is not a zombie."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state != "Z"


@pytest.mark.parametrize("whom, shared", [("parent", False), ("group", False), ("parent", True)])
def test_sigterm_stops_the_pool_and_no_queued_task_starts(tmp_path, whom, shared):
    """SIGTERM to a pool's parent (or its whole group; a pool of its own or a shared one): exit 143, running tasks
    stopped, queued ones never start.

    Before the fix the parent died at once and its workers went on with the
    tasks already queued to them (a LAMMPS batch ran on, orphaned).
    """
    import os
    import signal
    import subprocess
    import sys
    import time

    here = Path(__file__).resolve().parent
    script = (f"import sys; sys.path.insert(0, {str(here)!r})\n"
              "import contactnet.workflows.parallel as P\n"
              "from workflow_inputs import sleeping_task\n"
              "P.TERM_GRACE = 2.0\n"
              f"tasks = [({str(tmp_path)!r}, k) for k in range(8)]\n"
              + ("with P.Executor(workers=2, max_pending=6) as ex:\n    list(P.run_tasks(sleeping_task, tasks, ex))\n"
                 if shared else "list(P.run_tasks(sleeping_task, tasks, P.Executor(workers=2, max_pending=6)))\n"))
    proc = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(list(tmp_path.glob("*.started"))) < 2 and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.2)
        started = sorted(tmp_path.glob("*.started"))
        assert [p.name for p in started] == ["0.started", "1.started"]
        pids = [int(p.read_text()) for p in started]
        t0 = time.monotonic()
        if whom == "parent":
            os.kill(proc.pid, signal.SIGTERM)
        else:
            os.killpg(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
        took = time.monotonic() - t0
        assert proc.returncode == 143, err
        assert "Traceback" not in err, err
        # the group's tasks stop on their own at once; the parent alone forwards SIGTERM after its grace of 2 s
        assert took < (10 if whom == "parent" else 5), took
        deadline = time.monotonic() + 10
        while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(pid) for pid in pids)
        time.sleep(1.0)                   # a queued task that wrongly started would have written its file by now
        assert sorted(p.name for p in tmp_path.glob("*.started")) == ["0.started", "1.started"]
    finally:                              # whatever failed, leave no process of this test behind
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for marker in tmp_path.glob("*.started"):
            with contextlib.suppress(OSError, ValueError):
                os.kill(int(marker.read_text()), signal.SIGKILL)


def test_a_running_task_learns_that_its_pool_stopped(tmp_path):
    """After one task fails, a long task running beside it sees stop_requested() and ends early (not 600 steps)."""
    import time

    from workflow_inputs import stepping_task

    from contactnet.workflows.parallel import stop_requested

    assert stop_requested() is False                       # outside a pool
    tasks = [(str(tmp_path), 0, False), (str(tmp_path), 1, True)]
    with pytest.raises(ValueError, match="task 1 failed"):
        list(run_tasks(stepping_task, tasks, Executor(workers=2)))
    done = tmp_path / "stepping.done"
    deadline = time.monotonic() + 20                       # 600 steps would take 30 s
    while not done.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert done.exists(), "the running task did not stop when its pool stopped"
    assert int(done.read_text()) < 300
