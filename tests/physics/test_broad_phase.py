"""The collision broad phases (direct pairs, a uniform grid per scenario) find exactly the pairs
that collide.

The reference is the plain definition: every pair of ships of one scenario goes through the
exact narrow phase (:func:`shiplab.physics.contact.first_contact`), in Python, with no broad
phase at all; each ship that touched another is collided and put back to its earliest contact.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shiplab.core.angles import wrap_2pi, wrap_pi
from shiplab.core.layout import C, F, ShipStatus
from shiplab.physics import contact


def _fleet(rng: np.random.Generator, n: int, n_scen: int, spread_m: float, far: bool):
    """``(prev, d, tb)``: ``n`` sailing ships of random sizes, poses and one-step moves."""
    tb = np.zeros((C.COUNT, n))
    tb[C.LENGTH] = rng.uniform(10.0, 320.0, n)
    tb[C.WIDTH] = tb[C.LENGTH] * rng.uniform(0.1, 0.2, n)
    tb[C.BOW] = tb[C.LENGTH] * rng.uniform(0.3, 0.7, n)
    tb[C.SCENARIO] = rng.integers(0, n_scen, n)
    tb[C.COLLISION_DISTANCE] = 0.0
    prev = np.zeros((F.COUNT, n))
    prev[F.X] = rng.uniform(0.0, spread_m, n)
    prev[F.Y] = rng.uniform(0.0, spread_m, n)
    if far:  # one ship far out: a wide, sparse layout
        prev[F.X, 0] = 5e6
    prev[F.PSI] = rng.uniform(0.0, 2 * math.pi, n)
    d = prev.copy()
    d[F.X] += rng.normal(0.0, 30.0, n)
    d[F.Y] += rng.normal(0.0, 30.0, n)
    d[F.PSI] = prev[F.PSI] + rng.normal(0.0, 0.1, n)
    d[F.U] = 5.0
    return prev, d, tb


def _reference(prev: np.ndarray, d: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """Every pair of a scenario through the exact test, no broad phase (see the module doc)."""
    out = d.copy()
    n = d.shape[1]
    ahead = np.maximum(tb[C.BOW], tb[C.LENGTH] - tb[C.BOW])
    radius = np.hypot(ahead, 0.5 * tb[C.WIDTH])
    first = np.full(n, np.inf)
    for i in range(n):
        for j in range(i + 1, n):
            if tb[C.SCENARIO, i] != tb[C.SCENARIO, j]:
                continue
            lam = contact.first_contact(prev, d, tb, i, j, radius, tb[C.COLLISION_DISTANCE, i])
            if lam >= 0.0:
                first[i] = min(first[i], lam)
                first[j] = min(first[j], lam)
    for i in np.nonzero(np.isfinite(first))[0]:
        lam = first[i]
        out[F.STATUS, i] = ShipStatus.COLLIDED
        out[F.X, i] = prev[F.X, i] + lam * (d[F.X, i] - prev[F.X, i])
        out[F.Y, i] = prev[F.Y, i] + lam * (d[F.Y, i] - prev[F.Y, i])
        out[F.PSI, i] = wrap_2pi(prev[F.PSI, i] + lam * wrap_pi(d[F.PSI, i] - prev[F.PSI, i]))
    return out


@pytest.mark.parametrize(
    ("n", "n_scen", "spread_m", "far"),
    [
        (40, 1, 2000.0, False),  # below contact.GRID_MIN_SHIPS: direct pairs
        (120, 3, 3000.0, False),
        (60, 2, 1500.0, True),
        (2, 1, 300.0, False),
        (300, 3, 6000.0, False),  # the grid
    ],
)
def test_grid_broad_phase_finds_the_same_collisions_as_every_pair(
    n: int, n_scen: int, spread_m: float, far: bool
) -> None:
    rng = np.random.default_rng(n * 7 + n_scen)
    n_collided = 0
    for _ in range(5):
        prev, d, tb = _fleet(rng, n, n_scen, spread_m, far)
        got = d.copy()
        contact._collide_hulls(got, tb, prev)
        want = _reference(prev, d, tb)
        assert np.array_equal(got[F.STATUS], want[F.STATUS])
        np.testing.assert_array_equal(got[[F.X, F.Y, F.PSI]], want[[F.X, F.Y, F.PSI]])
        n_collided += int((got[F.STATUS] == ShipStatus.COLLIDED).sum())
    if n > 2:
        assert n_collided > 0  # the layouts are dense enough to test collisions at all


@pytest.mark.parametrize("n", [80, 300])
def test_direct_pairs_and_the_grid_give_the_same_bits(n: int) -> None:
    # the direct pairs (small fleets, and the fallback where grid keys cannot be formed) and the
    # grid find the same collisions at the same first contacts, to the bit
    rng = np.random.default_rng(3)
    prev, d, tb = _fleet(rng, n, 2, 2000.0 * math.sqrt(n / 80), False)
    radius, reach = contact._pair_radius(d, tb, prev)
    by_grid, by_pairs = d.copy(), d.copy()
    c_grid = np.full(n, contact.NO_CONTACT)
    c_pairs = np.full(n, contact.NO_CONTACT)
    assert contact._grid_pairs(by_grid, tb, prev, radius, reach, c_grid)
    contact._near_pairs(by_pairs, tb, prev, radius, reach, c_pairs)
    assert np.array_equal(by_grid[F.STATUS], by_pairs[F.STATUS])
    assert np.array_equal(c_grid, c_pairs)
    assert (c_grid <= 1.0).any()
    assert contact.GRID_MIN_SHIPS <= 300  # both sizes take their own path in _collide_hulls


def test_grid_keys_refuse_layouts_they_cannot_hold() -> None:
    tb = np.zeros((C.COUNT, 2))
    d = np.zeros((F.COUNT, 2))
    d[F.X] = [0.0, 1e7]
    d[F.Y] = [0.0, 1e7]
    # 1e7 m both ways in cells of 1e-6 m: 1e26 cells, far beyond int64 keys
    assert not contact._cell_keys(d, tb, 1e-6)[-1]
    d[F.X, 1] = math.nan
    assert not contact._cell_keys(d, tb, 100.0)[-1]
