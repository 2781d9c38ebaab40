"""Fixtures shared by the test files (the builders behind them live in tests/helpers.py)."""

from __future__ import annotations

from collections.abc import Callable

import pytest

import shiplab
from tests.helpers import head_on_pair


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The slow tests (minutes each: the first-run installs) first, so that under
    ``pytest -n`` (scripts/test.sh) one worker starts on them while the others share the rest."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


@pytest.fixture(scope="session")
def head_on() -> Callable[..., shiplab.Scenario]:
    """``head_on(agent_a="colreg", agent_b=None)``: the head-on lifeboat pair with those agents."""
    return head_on_pair
