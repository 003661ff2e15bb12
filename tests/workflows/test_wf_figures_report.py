"""Figures from files (what 'contactnet plot' draws) and the HTML report."""

from __future__ import annotations

import weakref

import numpy as np
import pytest

from contactnet.workflows import AnalysisOptions, analyze_inputs, expand_inputs, write_table
from contactnet.workflows import batch
from contactnet.workflows.figures import figure_from_file, jamming_onsets, report_from_file

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def analysed_store(tmp_path_factory):
    from workflow_inputs import write_store

    store_path = write_store(tmp_path_factory.mktemp("fig") / "run.h5")
    result = analyze_inputs(expand_inputs([str(store_path)]))
    write_table(store_path, result.columns, sources=result.sources)
    return store_path


@pytest.mark.parametrize("kind", ["snapshot", "rose", "mrig", "timeseries", "correlation"])
def test_figure_kinds_from_a_store(analysed_store, kind):
    fig = figure_from_file(kind, str(analysed_store), dpi=30)
    assert fig.axes and all(ax.has_data() for ax in fig.axes if ax.get_visible())


def test_timeseries_marks_jamming(analysed_store):
    fig = figure_from_file("timeseries", str(analysed_store), dpi=30)
    # the fixture's rate turns negative at frame 3 (strain 0.75): one dashed line per panel there
    lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert lines and all(np.allclose(ln.get_xdata(), 0.75) for ln in lines)
    assert jamming_onsets([0, 1, 2, 3, 4], [1.0, -1.0, -2.0, 1.0, -1.0]) == [1.0, 4.0]


def test_report_pictures_the_store(analysed_store, tmp_path):
    html = report_from_file(analysed_store, tmp_path / "r.html")
    page = html.read_text()
    assert page.startswith("<!DOCTYPE html>") and page.count("data:image/png;base64,") == 4
    for text in ("f_rig", "Snapshot: rigid clusters", "P(m_rig)", "Time series", "g(θ)", "analysis/"):
        assert text in page


def test_a_task_holds_one_frame_at_a_time(store_path, monkeypatch):
    alive = set()
    peak = [0]
    original = batch.iter_frames

    def tracking(spec, selection):
        for k, snap, scalars in original(spec, selection):
            alive.add(k)
            weakref.finalize(snap, alive.discard, k)
            peak[0] = max(peak[0], len(alive))
            yield k, snap, scalars
            del snap

    monkeypatch.setattr(batch, "iter_frames", tracking)
    rows = batch.analyze_task(batch.AnalysisTask(0, expand_inputs([str(store_path)])[0], batch.FrameSelection(),
                                                 AnalysisOptions(analyses=("network",))))
    assert len(rows) == 4 and peak[0] <= 2      # the frame being analysed and, briefly, the next one


def test_flow_curve_fit_recovers_a_known_model():
    from contactnet.rheology import WyartCates
    from contactnet.workflows.figures import fit_flow_curve

    true = WyartCates(0.2205, 0.4850, 0.6470, 0.5815, 1.87)
    phi, sig = np.meshgrid(np.linspace(0.40, 0.55, 6), [0.01, 1.0, 3.0, 2000.0])
    cols = {"phi": phi.ravel(), "stress": sig.ravel(), "eta_r": true.viscosity(phi, sig).ravel(),
            "jammed": np.zeros(phi.size, dtype=np.int64)}
    fit = fit_flow_curve(cols)
    assert fit is not None and fit.phi_j0 == pytest.approx(0.647, abs=2e-3)
    assert fit.phi_jmu == pytest.approx(0.5815, abs=2e-3)
    # too few points to constrain both branches: no fit, no error
    assert fit_flow_curve({k: v[:3] for k, v in cols.items()}) is None
