"""Analysis tables: one row per frame, one 1-D column per quantity; HDF5, CSV and Parquet.

The HDF5 layout is deliberately plain so that any reader finds it with h5py
alone::

    OUT.h5
      analysis/            group, attrs: contactnet_version, n_rows, sources (JSON list of input paths)
        frame              int64 (T,)  frame index within its input file
        source             int64 (T,)  index into attrs["sources"]
        m_rig, z_mean, ... float64 (T,) one dataset per quantity (NaN where not computed)
      analysis_summary/    (optional) attrs only: the series summary

``h5py.File("OUT.h5")["analysis/m_rig"][...]`` is the m_rig time series.

When OUT.h5 is a :class:`contactnet.io.SnapshotStore` (analysis written beside
the frames), the table is also written through the store's crash-safe
``write_table("analysis", ...)``, so ``SnapshotStore(OUT).table("analysis")``
returns it too; the plain ``analysis/`` group is a copy of the same columns
(a few numbers per frame) kept for readers that know only h5py.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import FormatError, require

__all__ = ["TABLE_GROUP", "SUMMARY_GROUP", "rows_to_columns", "write_table", "read_table", "write_csv",
           "write_parquet", "write_summary", "read_summary", "is_store"]

#: HDF5 group holding the per-frame table.
TABLE_GROUP = "analysis"
#: HDF5 group whose attributes hold the series summary.
SUMMARY_GROUP = "analysis_summary"

_INT_COLUMNS = ("frame", "source", "timestep", "n_particles", "n_contacts")


def rows_to_columns(rows, first=("source", "frame")) -> dict:
    """Turn a list of flat dicts (one per frame) into ordered 1-D columns.

    Parameters
    ----------
    rows : sequence of dict of str to scalar
        Rows may miss keys (an analysis that did not apply); those cells are
        NaN (``-1`` in integer columns).
    first : sequence of str
        Columns placed first, in this order, when present.

    Returns
    -------
    dict of str to numpy.ndarray, shape (T,)
        Integer columns for frame/source/timestep/count-like keys, float64
        for the rest.

    Examples
    --------
    >>> cols = rows_to_columns([{"frame": 0, "m_rig": 0.5}, {"frame": 1}])
    >>> cols["m_rig"].tolist()
    [0.5, nan]
    """
    names = []
    seen = set()
    for key in first:
        if any(key in r for r in rows):
            names.append(key)
            seen.add(key)
    for r in rows:
        for key in r:
            if key not in seen:
                names.append(key)
                seen.add(key)
    out = {}
    for key in names:
        values = [r.get(key) for r in rows]
        integer = key in _INT_COLUMNS or all(isinstance(v, (bool, np.bool_, int, np.integer)) for v in values)
        if integer and all(v is not None for v in values):
            out[key] = np.asarray(values, dtype=np.int64)
        else:
            out[key] = np.asarray([np.nan if v is None else float(v) for v in values], dtype=np.float64)
    return out


def write_table(path, columns: dict, *, sources=(), group: str = TABLE_GROUP, attrs=None) -> Path:
    """Write (or replace) the table ``group`` in the HDF5 file ``path`` as 1-D datasets.

    The file is opened in append mode, so the table can sit beside the frames
    of a :class:`contactnet.io.SnapshotStore`; only ``group`` is replaced.

    Parameters
    ----------
    path : str or Path
        HDF5 file (created when missing).
    columns : dict of str to array_like, shape (T,)
        All of the same length.
    sources : sequence of str
        Input paths that the ``source`` column indexes.
    group : str
        Group name (default ``"analysis"``).
    attrs : dict, optional
        Extra JSON-serialisable attributes of the group.

    Returns
    -------
    Path

    Raises
    ------
    FormatError
        Columns of different lengths or a column that is not 1-D.
    """
    h5py = require("h5py", "HDF5 tables")
    import contactnet

    path = Path(path)
    lengths = {k: np.shape(v) for k, v in columns.items()}
    n = None
    for key, shape in lengths.items():
        if len(shape) != 1 or (n is not None and shape[0] != n):
            raise FormatError(f"table column {key!r} has shape {shape}; every column must be 1-D of the same "
                              f"length", path=path)
        n = shape[0]
    path.parent.mkdir(parents=True, exist_ok=True)
    if is_store(path):
        from ..io import SnapshotStore

        with SnapshotStore(path, "a") as store:
            store.write_table(group, {k: np.asarray(v) for k, v in columns.items()})
    with h5py.File(path, "a") as f:
        if group in f:
            del f[group]
        g = f.create_group(group)
        g.attrs["contactnet_version"] = contactnet.__version__
        g.attrs["n_rows"] = 0 if n is None else int(n)
        g.attrs["sources"] = json.dumps([str(s) for s in sources])
        g.attrs["columns"] = json.dumps(list(columns))
        for key, value in (attrs or {}).items():
            g.attrs[key] = json.dumps(value) if not isinstance(value, (int, float, str)) else value
        for key, value in columns.items():
            g.create_dataset(key, data=np.asarray(value))
    return path


def is_store(path) -> bool:
    """Is ``path`` an existing contactnet snapshot store (root attribute ``format``)?"""
    import os

    if not os.path.exists(path):
        return False
    h5py = require("h5py", "HDF5 tables")
    try:
        with h5py.File(path, "r") as f:
            fmt = f.attrs.get("format")
    except OSError:
        # a store whose writer was killed cannot be opened by plain h5py; SnapshotStore recovers it
        with open(path, "rb") as fh:
            return fh.read(8) == b"\x89HDF\r\n\x1a\n"
    if isinstance(fmt, bytes):
        fmt = fmt.decode()
    return fmt == "contactnet.SnapshotStore"


def read_table(path, group: str = TABLE_GROUP):
    """Read a table written by :func:`write_table`.

    Returns
    -------
    columns : dict of str to numpy.ndarray
        In the order written.
    sources : list of str

    Raises
    ------
    FormatError
        When the file holds no such group.
    """
    h5py = require("h5py", "HDF5 tables")
    with h5py.File(path, "r") as f:
        if group not in f:
            raise FormatError(f"no analysis table (group '{group}/'); run 'contactnet analyze' first", path=path)
        g = f[group]
        order = json.loads(g.attrs.get("columns", "[]")) or list(g)
        columns = {k: g[k][...] for k in order if k in g}
        sources = json.loads(g.attrs.get("sources", "[]"))
    return columns, sources


def write_summary(path, summary: dict, group: str = SUMMARY_GROUP) -> None:
    """Store the series summary (flat dict of scalars) as attributes of ``group``."""
    h5py = require("h5py", "HDF5 tables")
    with h5py.File(path, "a") as f:
        if group in f:
            del f[group]
        g = f.create_group(group)
        for key, value in summary.items():
            g.attrs[key] = value


def read_summary(path, group: str = SUMMARY_GROUP) -> dict:
    """The series summary written by :func:`write_summary` (empty dict when absent)."""
    h5py = require("h5py", "HDF5 tables")
    with h5py.File(path, "r") as f:
        if group not in f:
            return {}
        return {k: (v.item() if hasattr(v, "item") else v) for k, v in f[group].attrs.items()}


def write_csv(path, columns: dict, sources=()) -> Path:
    """Write the table as CSV (header line, one row per frame; a ``source_path`` column when sources given)."""
    import csv

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        extra = ["source_path"] if sources and "source" in columns else []
        w.writerow(names + extra)
        for r in range(n):
            row = [_fmt(columns[k][r]) for k in names]
            if extra:
                row.append(sources[int(columns["source"][r])])
            w.writerow(row)
    return path


def _fmt(v):
    if isinstance(v, (np.integer, int)):
        return str(int(v))
    return repr(float(v))


def write_parquet(path, columns: dict) -> Path:
    """Write the table as Parquet (needs pyarrow)."""
    pa = require("pyarrow", "Parquet output")
    import pyarrow.parquet as pq

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.table({k: np.asarray(v) for k, v in columns.items()}), path)
    del pa
    return path
