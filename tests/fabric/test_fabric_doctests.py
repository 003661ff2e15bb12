"""The Examples sections of contactnet.fabric run as tests (they are documentation a user copies)."""

import doctest
import importlib

import pytest

MODULES = ["tensor", "angular", "pair_distribution", "bond_order", "stress", "correlations"]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    module = importlib.import_module(f"contactnet.fabric.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0
    assert result.failed == 0
