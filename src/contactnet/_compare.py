"""Comparing run configurations, in one place: whether two agree, and which keys differ.

The LF-DEM and LAMMPS sweeps match finished points within the digits of
their folder names; the LAMMPS driver, its sweeps and the ``yield_ms``
batches name the keys that differ when they refuse a run made with other
parameters.
"""

from __future__ import annotations

import numpy as np

__all__ = ["same_values", "differences", "VALUE_RTOL"]

#: Relative tolerance within which a grid value matches a finished (or
#: interrupted) point: the 6 significant digits of the folder names.
VALUE_RTOL = 1e-5


def same_values(a, b, rtol: float = VALUE_RTOL) -> bool:
    """Whether two configurations (dicts, lists, numbers, strings) agree, numbers within ``rtol``.

    See Also
    --------
    differences : names what differs
    contactnet.workflows.sweep.run_sweep_point : matches finished points with it
    contactnet.workflows.lammps_runs.run_lammps_point : and the LAMMPS sweeps' and batches' finished runs

    Examples
    --------
    >>> same_values({"stress": 3.1622776601683795, "n": 100}, {"stress": 3.16228, "n": 100})
    True
    >>> same_values({"stress": 3.2}, {"stress": 3.16228})
    False
    """
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_values(a[k], b[k], rtol) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same_values(x, y, rtol) for x, y in zip(a, b))
    numbers = (int, float, np.integer, np.floating)
    if isinstance(a, numbers) and isinstance(b, numbers) and not isinstance(a, bool) and not isinstance(b, bool):
        return bool(a == b or abs(float(a) - float(b)) <= rtol * max(abs(float(a)), abs(float(b))))
    return a == b


def differences(before, now, rtol: float = 0.0) -> list:
    """``key=old (now new)`` for every key whose values differ (:func:`same_values`), nested dicts flattened.

    Parameters
    ----------
    before, now : dict
        Two configurations (JSON-like).
    rtol : float
        Relative tolerance for numbers (0: exact).

    Returns
    -------
    list of str
        In sorted key order; the keys of nested dicts appear without their
        parent's name.

    See Also
    --------
    same_values : the comparison.

    Examples
    --------
    >>> differences({"params": {"mu": 1.0, "n": 4}, "steps": 10}, {"params": {"mu": 2.0, "n": 4}, "steps": 20})
    ['mu=1.0 (now 2.0)', 'steps=10 (now 20)']
    """
    out = []
    for key in sorted(set(before) | set(now)):
        b, n = before.get(key), now.get(key)
        if isinstance(b, dict) and isinstance(n, dict):
            out += differences(b, n, rtol)
        elif not same_values(b, n, rtol):
            out.append(f"{key}={b!r} (now {n!r})")
    return out
