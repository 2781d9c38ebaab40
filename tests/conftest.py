"""Fixtures shared by the test files (the builders behind them live in tests/helpers.py)."""

from __future__ import annotations

from collections.abc import Callable

import pytest

import shiplab
from tests.helpers import head_on_pair


@pytest.fixture(scope="session")
def head_on() -> Callable[..., shiplab.Scenario]:
    """``head_on(agent_a="colreg", agent_b=None)``: the head-on lifeboat pair with those agents."""
    return head_on_pair
