"""Fixtures of the workflow tests; the input builders live in workflow_inputs.py."""

from __future__ import annotations

import pytest
from workflow_inputs import write_store


@pytest.fixture
def store_path(tmp_path):
    return write_store(tmp_path / "run.h5")
