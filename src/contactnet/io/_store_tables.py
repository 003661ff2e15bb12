"""Tables of a :class:`~contactnet.io.SnapshotStore`: time series (``append_row``) and results (``write_table``).

Time-series tables live in ``/series`` (float64 columns, unfiltered chunks
rewritten in place, created through the store's copy-on-write); analysis
tables in ``/tables`` (any numeric dtype, gzip, created in place).
"""

from __future__ import annotations

import time as _time

import numpy as np

from ..errors import FormatError, ValidationError

__all__ = ["TablesMixin", "TABLE_CHUNK", "COMPRESSION"]

TABLE_CHUNK = 1024
COMPRESSION = {"compression": "gzip", "compression_opts": 1, "shuffle": True, "fletcher32": True}


class TablesMixin:
    """The table methods of :class:`~contactnet.io.SnapshotStore` (see there)."""

    # ------------------------------------------------------------------
    # tables
    def tables(self) -> list[str]:
        """Names of the tables in the store."""
        return sorted(set(self._catalog["tables"]) | set(self._pending))

    def _create_table(self, name: str, dtypes: dict, appendable: bool):
        if appendable:
            self._begin_schema_change()
        tid = self._new_id()
        group = f"/series/t{tid:04d}" if appendable else f"/tables/t{tid:04d}"
        self._file.require_group(group.rsplit("/", 1)[0])
        self._file.create_group(group)
        self._catalog["tables"][name] = {"path": group, "columns": [], "appendable": appendable}
        self._table_rows[name] = 0
        for col, dtype in dtypes.items():
            self._add_column(name, col, np.dtype(dtype))
        self._dirty = self._catalog_dirty = True

    def _add_column(self, table: str, column: str, dtype: np.dtype, rows: int | None = None):
        spec = self._catalog["tables"][table]
        if spec["appendable"]:
            self._begin_schema_change()
        path = f"{spec['path']}/c{len(spec['columns']):04d}"
        rows = self._table_rows.get(table, 0) if rows is None else rows
        kwargs = {} if spec["appendable"] else COMPRESSION
        fill = np.nan if dtype.kind == "f" else 0
        self._file.create_dataset(path, shape=(rows,), maxshape=(None,), dtype=dtype,
                                  chunks=(TABLE_CHUNK,), fillvalue=fill, **kwargs)
        spec["columns"].append([column, path])
        self._dirty = self._catalog_dirty = True

    def append_row(self, table: str, row: dict) -> None:
        """Append one row to a time-series table (created on first use).

        Parameters
        ----------
        table : str
            Table name, e.g. ``"timeseries"``.
        row : dict of str to float
            Column values.  A new column is added (earlier rows NaN); a column
            missing from the row gets NaN.

        Raises
        ------
        ValidationError
            Non-numeric values, or a read-only store.

        Notes
        -----
        Rows are buffered and committed at the next :meth:`append`,
        :meth:`flush` or :meth:`close`, or after ``commit_interval`` seconds;
        a kill loses at most the rows since the last commit.
        """
        self._require_writable()
        if not isinstance(table, str) or not table:
            raise ValidationError(f"table name must be a non-empty string (got {table!r})", name="table")
        clean = {}
        for key, value in dict(row).items():
            try:
                clean[str(key)] = float(value)
            except (TypeError, ValueError):
                raise ValidationError(f"table {table!r} column {key!r}: value {value!r} is not a number",
                                      name=str(key)) from None
        self._pending.setdefault(table, []).append(clean)
        if len(self._pending[table]) >= 4096 or \
                _time.monotonic() - self._last_commit > self.commit_interval:
            self.flush()

    def _write_pending(self):
        for table, rows in list(self._pending.items()):
            if not rows:
                continue
            keys = []
            for r in rows:
                for key in r:
                    if key not in keys:
                        keys.append(key)
            columns = {key: np.array([r.get(key, np.nan) for r in rows], dtype=np.float64) for key in keys}
            if table not in self._catalog["tables"]:
                self._create_table(table, {key: np.float64 for key in keys}, appendable=True)
            self._write_table_rows(table, columns, fill_missing=True)
        self._pending = {}

    def _write_table_rows(self, table: str, columns: dict, fill_missing: bool = False):
        spec = self._catalog["tables"][table]
        existing = dict((c, p) for c, p in spec["columns"])
        n_new = len(next(iter(columns.values()))) if columns else 0
        start = self._table_rows.get(table, 0)
        for key, arr in columns.items():
            if key not in existing:
                if not fill_missing:
                    raise ValidationError(f"table {table!r} has no column {key!r} (columns: {list(existing)})",
                                          name=key)
                self._add_column(table, key, np.dtype(np.float64), rows=start)
                existing[key] = spec["columns"][-1][1]
        for key, path in existing.items():
            ds = self._ds(path)
            if key in columns:
                values = columns[key]
                if values.dtype != ds.dtype:
                    cast = values.astype(ds.dtype)
                    if not np.array_equal(cast, values, equal_nan=ds.dtype.kind in "fc"):
                        raise ValidationError(f"table {table!r} column {key!r} holds {ds.dtype}; the values "
                                              f"given do not convert exactly", name=key)
                    values = cast
            elif ds.dtype.kind in "fc":
                values = np.full(n_new, np.nan, dtype=ds.dtype)
            else:
                raise ValidationError(f"table {table!r}: integer column {key!r} is missing from the new rows",
                                      name=key)
            if ds.shape[0] < start + n_new:
                ds.resize((max(start + n_new, min(2 * ds.shape[0], start + n_new + 65536)),))
            if n_new:
                ds[start:start + n_new] = values
        self._table_rows[table] = start + n_new
        self._dirty = True

    def write_table(self, name: str, columns: dict, *, append: bool = False) -> None:
        """Write an analysis table beside the frames and commit.

        Parameters
        ----------
        name : str
            Table name.
        columns : dict of str to array_like, each shape (n_rows,)
            Columns of equal length; any numeric or boolean dtype, kept exactly.
        append : bool
            False (default): replace a table of that name.  True: add the rows
            to the existing table (same column names; values must convert to
            the stored dtypes exactly); creates the table when missing.

        Raises
        ------
        ValidationError
            Columns of different lengths, non-numeric or multi-dimensional
            columns, a column mismatch on append, or a read-only store.
        """
        self._require_writable()
        if not isinstance(name, str) or not name:
            raise ValidationError(f"table name must be a non-empty string (got {name!r})", name="name")
        clean = {}
        for key, value in dict(columns).items():
            arr = np.ascontiguousarray(np.asarray(value))
            if arr.ndim != 1 or arr.dtype.kind not in "biufc":
                raise ValidationError(f"table {name!r} column {key!r} must be a 1-D numeric array (got shape "
                                      f"{arr.shape}, dtype {arr.dtype})", name=str(key))
            clean[str(key)] = arr
        lengths = {k: len(v) for k, v in clean.items()}
        if len(set(lengths.values())) > 1:
            raise ValidationError(f"table {name!r} columns differ in length: {lengths}", name="columns")
        self._write_pending()
        if append and name in self._catalog["tables"]:
            have = [c for c, _ in self._catalog["tables"][name]["columns"]]
            if sorted(have) != sorted(clean):
                raise ValidationError(f"table {name!r} has columns {have}; append() got {list(clean)}",
                                      name="columns")
        else:
            self._pending.pop(name, None)
            self._catalog["tables"].pop(name, None)
            self._create_table(name, {k: v.dtype for k, v in clean.items()}, appendable=False)
        self._write_table_rows(name, clean)
        self._do_commit()

    def table(self, name: str) -> dict:
        """The columns of a table as a dict of 1-D numpy arrays (committed and buffered rows).

        Raises
        ------
        ValidationError
            No table of that name.
        """
        self._require_open()
        if name not in self._catalog["tables"] and name not in self._pending:
            raise ValidationError(f"no table {name!r} in {self.path} (tables: {self.tables()})", name="name")
        out = {}
        if name in self._catalog["tables"]:
            rows = self._table_rows.get(name, 0)
            for col, path in self._catalog["tables"][name]["columns"]:
                try:
                    out[col] = self._ds(path)[:rows]
                except OSError as exc:
                    raise FormatError(f"table {name!r} column {col!r} is unreadable ({exc})", self.path) from None
        pending = self._pending.get(name, [])
        if pending:
            n_old = len(next(iter(out.values()))) if out else 0
            keys = list(out)
            for r in pending:
                keys += [k for k in r if k not in keys]
            for key in keys:
                old = out.get(key, np.full(n_old, np.nan))
                new = np.array([r.get(key, np.nan) for r in pending], dtype=np.float64)
                out[key] = np.concatenate([old.astype(np.result_type(old.dtype, np.float64)), new])
        return out
