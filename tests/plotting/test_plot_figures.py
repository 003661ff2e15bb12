"""Every figure kind: drawn headless, an image of the expected size, not blank, equal to its reference."""

from __future__ import annotations

import os

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from plot_cases import CASES, reference_path  # noqa: E402

from contactnet.plotting import save_figure  # noqa: E402


def _read(path):
    from matplotlib.image import imread

    return imread(path)


def _rms(a, b):
    return float(np.sqrt(np.mean((255.0 * (a[..., :3] - b[..., :3])) ** 2)))


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs")
    paths = {}
    for kind, case in CASES.items():
        fig = case()
        paths[kind] = (save_figure(fig, out / f"{kind}.png"), fig)
    return paths


@pytest.mark.parametrize("kind", sorted(CASES))
def test_image_has_expected_size_and_content(rendered, kind):
    path, fig = rendered[kind]
    img = _read(path)
    w, h = fig.get_size_inches() * fig.dpi
    assert img.shape[:2] == (int(round(h)), int(round(w)))
    rgb = img[..., :3]
    # not blank: a good share of pixels differ from the white background, with several distinct colours
    assert np.mean(np.any(rgb < 0.95, axis=-1)) > 0.03
    assert len(np.unique(np.round(rgb.reshape(-1, 3), 2), axis=0)) > 8


@pytest.mark.parametrize("kind", sorted(CASES))
def test_image_matches_reference(rendered, kind):
    path, _ = rendered[kind]
    ref = reference_path(kind)
    assert os.path.exists(ref), f"missing reference image {ref}; run python tests/plotting/plot_cases.py {kind}"
    a, b = _read(path), _read(ref)
    assert a.shape == b.shape
    assert _rms(a, b) < 6.0


def test_reference_comparison_detects_a_different_figure(rendered):
    # the comparison above must be able to fail: the time series against the m_rig reference
    a = _read(rendered["mrig"][0])
    b = _read(reference_path("mrig"))
    c = _read(rendered["snapshot"][0])
    assert _rms(a, b) < 6.0
    d = _read(reference_path("rose"))
    assert c.shape == d.shape and _rms(c, d) > 20.0
