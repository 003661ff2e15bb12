"""Small deterministic inputs for the workflow tests (imported by name: conftest.py is not importable reliably)."""

from __future__ import annotations

import numpy as np

from contactnet import Box, Contacts, Snapshot
from contactnet.generators import jittered_lattice_network


def force_network(n, p, seed, mu=1.0, strain=None, tilt=0.0):
    """A jittered-lattice network with Coulomb-consistent contact forces (states from the generator)."""
    base = jittered_lattice_network(n, p, seed=seed)
    c = base.contacts
    rng = np.random.default_rng(seed + 1000)
    fn = rng.uniform(0.5, 1.5, len(c))
    nrm = c.branch / np.linalg.norm(c.branch, axis=1)[:, None]
    perp = np.stack([-nrm[:, 1], nrm[:, 0]], axis=1)
    ratio = np.where(c.state == 1, mu, rng.uniform(0.0, 0.8 * mu, len(c)))
    ft = (ratio * fn * rng.choice([-1.0, 1.0], len(c)))[:, None] * perp
    contacts = Contacts(c.i, c.j, state=c.state, normal_force=fn, tangential_force=ft, branch=c.branch)
    return Snapshot(base.positions, base.radii, Box(base.box.lengths, tilt=tilt), contacts,
                    species=(np.arange(base.n_particles) % 2), strain=strain, time=strain)


P_SERIES = (0.2, 0.5, 0.8, 0.95, 0.35, 0.65)


def write_store(path, n_frames=4, n=36, seed=0):
    """A store of ``n_frames`` networks with a time-series table holding rate and eta_r at each frame."""
    from contactnet.io import SnapshotStore

    with SnapshotStore(path, "w") as store:
        for k in range(n_frames):
            strain = 0.25 * k
            store.append(force_network(n, P_SERIES[k % len(P_SERIES)], seed + k, strain=strain))
            store.append_row("timeseries", {"strain": strain + 0.125, "rate": 9.0, "eta_r": -1.0})
            store.append_row("timeseries", {"strain": strain, "rate": 1.0 - 0.5 * k, "eta_r": 10.0 + k})
    return path


def sleeping_task(arg):
    """A pool task that stops at SIGTERM as the LAMMPS driver does: ``(folder, k)`` -> ``k``.

    Writes ``folder/k.started`` holding its process id, then sleeps up to
    ``seconds`` (default 120); a SIGTERM meanwhile raises ``SystemExit(143)``.
    """
    import os
    import signal
    import time
    from pathlib import Path

    from contactnet._signals import SignalFlag

    folder, k, *rest = arg
    seconds = rest[0] if rest else 120.0
    with SignalFlag(signal.SIGTERM) as flag:
        Path(folder, f"{k}.started").write_text(str(os.getpid()))
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if flag.received is not None:
                raise SystemExit(143)
            time.sleep(0.05)
    return k


def stepping_task(arg):
    """A pool task of many short steps that checks ``stop_requested`` between them: ``(folder, k, fail)``.

    With ``fail`` it waits until its sibling has written ``folder/stepping``,
    then raises ValueError; otherwise it takes up to 600 steps of 0.05 s,
    writes the number taken to ``folder/stepping`` after each, and stops
    early once its pool has stopped.
    """
    import time
    from pathlib import Path

    from contactnet.workflows.parallel import stop_requested

    folder, k, fail = arg
    out = Path(folder, "stepping")
    if fail:
        deadline = time.monotonic() + 60
        while not out.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        raise ValueError(f"task {k} failed")
    for step in range(1, 601):
        if stop_requested():
            break
        time.sleep(0.05)
        out.write_text(str(step))
    Path(folder, "stepping.done").write_text(str(step))
    return k
