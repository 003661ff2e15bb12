"""Workflows: per-frame analysis, batch runs over many files (processes or Dask), sweeps, reports.

The layer the ``contactnet`` command is a thin shell over; everything it does
is callable from Python:

>>> from contactnet.generators import jittered_lattice_network
>>> from contactnet.workflows import analyze_snapshots, summarize, rows_to_columns
>>> rows = analyze_snapshots(jittered_lattice_network(100, p, seed=0) for p in (0.3, 0.6, 0.9))
>>> summary = summarize(rows_to_columns(rows))
>>> sorted(k for k in summary if k in ("f_rig", "var_m_rig"))
['f_rig', 'var_m_rig']
"""

from __future__ import annotations

from .analyze import (ANALYSES, COLUMN_DOCS, AnalysisOptions, analyze_snapshot, analyze_snapshots, format_summary,
                      prepare_snapshot, summarize)
from .batch import (AnalysisResult, AnalysisTask, analysis_inputs, analyze_inputs, analyze_task, plan_tasks,
                    write_analysis)
from .parallel import Executor, default_workers, run_tasks, stop_requested
from .sources import FrameSelection, InputSpec, detect_kind, expand_inputs, iter_frames, parse_frames
from .table import (SUMMARY_GROUP, TABLE_GROUP, read_summary, read_table, rows_to_columns, write_csv, write_parquet,
                    write_summary, write_table)

__all__ = [
    "ANALYSES", "COLUMN_DOCS", "AnalysisOptions", "analyze_snapshot", "analyze_snapshots", "prepare_snapshot",
    "summarize", "format_summary", "AnalysisResult", "AnalysisTask", "analyze_inputs", "analyze_task", "plan_tasks",
    "write_analysis", "analysis_inputs",
    "Executor", "default_workers", "run_tasks", "stop_requested", "FrameSelection", "InputSpec", "detect_kind",
    "expand_inputs", "iter_frames", "parse_frames", "TABLE_GROUP", "SUMMARY_GROUP", "read_table", "write_table",
    "rows_to_columns", "write_csv", "write_parquet", "write_summary", "read_summary",
]
