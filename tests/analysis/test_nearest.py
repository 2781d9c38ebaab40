"""The records' nearest-ship search: the grid of large fleets and numpy's direct search of small
ones give the index of the plain definition (the closest other ship of the same scenario by
``hypot`` of the differences, ties to the lowest index, -1 alone)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shiplab.analysis import records


def _plain(x: np.ndarray, y: np.ndarray, group: np.ndarray) -> np.ndarray:
    """The definition, in Python loops."""
    out = np.full(x.shape, -1, dtype=np.int64)
    for t in range(x.shape[0]):
        for i in range(x.shape[1]):
            best, best_j = math.inf, -1
            for j in range(x.shape[1]):
                if j == i or group[j] != group[i]:
                    continue
                dist = math.hypot(x[t, j] - x[t, i], y[t, j] - y[t, i])
                if dist < best:
                    best, best_j = dist, j
            out[t, i] = best_j
    return out


@pytest.mark.parametrize("n", [1, 2, 3, 7, 64, 65, 90])
def test_both_searches_find_the_plain_nearest_ship(n: int) -> None:
    rng = np.random.default_rng(n)
    x = rng.normal(0.0, 1000.0, (12, n))
    y = rng.normal(0.0, 1000.0, (12, n))
    x[::2] = np.round(x[::2] / 300.0) * 300.0  # every other step on a coarse lattice: exact ties
    y[::2] = np.round(y[::2] / 300.0) * 300.0
    _, group = np.unique(rng.integers(0, 3, n), return_inverse=True)
    group = group.astype(np.int64)
    want = _plain(x, y, group)
    by_grid = records._nearest_steps(
        np.ascontiguousarray(x), np.ascontiguousarray(y), group, int(group.max()) + 1
    )
    assert np.array_equal(by_grid, want)
    assert np.array_equal(records._nearest_direct(x, y, group), want)
    stack = np.zeros((12, 16, n))
    stack[:, 0], stack[:, 1] = x, y  # F.X, F.Y
    _, _, index = records._closest(stack, group)  # the one the records use, by fleet size
    assert np.array_equal(index, want)
    assert (n > records.NEAREST_DIRECT_MAX_SHIPS) == (n in (65, 90))
