"""SimState / ShipParams: read-only arrays, frozen dataclasses, pickling, sharing, replace()."""

from __future__ import annotations

import copy
import dataclasses
import pickle

import numpy as np
import pytest

import shiplab
from shiplab.core.state import C, F, ShipParams, ShipStatus, SimState
from shiplab.scenario.schema import Scenario, ShipSpec


def _state(n_steps: int = 3) -> SimState:
    sc = Scenario(
        name="t",
        ships=[
            ShipSpec(id="a", preset="lifeboat", position=(0, 0), speed_kn=10, rudder_deg=20),
            ShipSpec(
                id="b",
                preset="oil_tanker",
                position=(2000, 0),
                speed_kn=8,
                destination=(5000, 3000),
                autopilot=True,
            ),
        ],
    )
    s = shiplab.make_state(sc)
    for _ in range(n_steps):
        s = shiplab.step(s, None)
    return s


def _arrays(s: SimState) -> list[np.ndarray]:
    return [s.data, s.params.table, s.params.route]


VIEWS = ("x", "y", "psi", "u", "v", "r", "delta", "n")


@pytest.mark.parametrize("fresh", [True, False], ids=["make_state", "after_step"])
def test_arrays_are_read_only(fresh):
    s = _state(0 if fresh else 2)
    for name in VIEWS:
        with pytest.raises(ValueError):
            getattr(s, name)[0] = 1.0
    with pytest.raises(ValueError):
        s.data[F.X, 0] = 1.0
    with pytest.raises(ValueError):
        s.data[...] = 0.0
    with pytest.raises(ValueError):
        s.params.table[C.LENGTH, 0] = 1.0
    with pytest.raises(ValueError):
        s.params.route[0, 0, 0] = 1.0
    with pytest.raises(ValueError):
        s.position[0, 0] = 1.0
    for a in _arrays(s):
        assert not a.flags.writeable


def test_constructor_copies_writable_input():
    s = _state(0)
    raw = np.array(s.data)  # writable
    s2 = SimState(data=raw, params=s.params)
    raw[F.X, 0] = 123.0
    assert s2.x[0] == s.x[0]
    assert not s2.data.flags.writeable
    with pytest.raises(ValueError):
        SimState(data=raw[:, :1], params=s.params)  # wrong shape


def test_dataclasses_are_frozen():
    s = _state(1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.t = 5.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.data = s.data.copy()  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.params.dt = 2.0  # type: ignore[misc]


def _assert_identical(a: SimState, b: SimState) -> None:
    assert a.data.tobytes() == b.data.tobytes()
    assert a.t == b.t and a.step_index == b.step_index
    assert a.params.table.tobytes() == b.params.table.tobytes()
    assert a.params.route.tobytes() == b.params.route.tobytes()
    assert a.params.ids == b.params.ids
    assert a.params.scenario_names == b.params.scenario_names
    assert a.params.models == b.params.models
    assert a.params.dt == b.params.dt
    for arr in _arrays(b):
        assert not arr.flags.writeable


@pytest.mark.parametrize(
    "roundtrip",
    [
        lambda s: pickle.loads(pickle.dumps(s, protocol=4)),
        lambda s: pickle.loads(pickle.dumps(s, protocol=5)),
        copy.deepcopy,
    ],
    ids=["pickle4", "pickle5", "deepcopy"],
)
def test_roundtrip_is_bit_identical_and_read_only(roundtrip):
    s = _state(5)
    s2 = roundtrip(s)
    assert s2 is not s
    _assert_identical(s, s2)
    with pytest.raises(ValueError):
        s2.x[0] = 1.0
    # and the copy steps exactly like the original
    _assert_identical(shiplab.step(s, None), shiplab.step(s2, None))


def test_pickle_protocol5_out_of_band_buffers_stay_read_only():
    s = _state(2)
    buffers: list[pickle.PickleBuffer] = []
    blob = pickle.dumps(s, protocol=5, buffer_callback=buffers.append)
    s2 = pickle.loads(blob, buffers=buffers)
    _assert_identical(s, s2)


def test_step_shares_params_by_reference():
    s0 = _state(0)
    s1 = shiplab.step(s0, shiplab.Controls.from_degrees(rudder_deg=-10))
    s2 = shiplab.step(s1, None, dt=0.5)
    assert s1.params is s0.params
    assert s2.params is s0.params
    assert s2.data is not s1.data


def test_batch_has_scenario_index_per_ship():
    sc1 = Scenario(
        name="one",
        ships=[
            ShipSpec(id="a", preset="lifeboat", position=(0, 0)),
            ShipSpec(id="b", preset="lifeboat", position=(100, 0)),
        ],
    )
    sc2 = Scenario(
        name="two",
        ships=[
            ShipSpec(id="a", preset="oil_tanker", position=(0, 0)),
            ShipSpec(id="c", preset="lifeboat", position=(0, 500)),
            ShipSpec(id="d", preset="lifeboat", position=(0, 900)),
        ],
    )
    s = shiplab.make_state([sc1, sc2])
    assert s.n_ships == 5
    assert s.params.n_scenarios == 2
    assert s.params.scenario_names == ("one", "two")
    assert s.scenario.tolist() == [0, 0, 1, 1, 1]
    assert s.params.ids == ("a", "b", "a", "c", "d")
    assert s.params.index_of("a", 0) == 0
    assert s.params.index_of("a", "two") == 2
    assert s.params.index_of("d", 1) == 4
    with pytest.raises(KeyError):
        s.params.index_of("c", 0)
    assert s.params.length[2] == pytest.approx(
        float(shiplab.presets.load("oil_tanker").ship["length_m"])
    )
    assert np.all(s.status == ShipStatus.SAILING)
    assert s.t == 0.0 and s.step_index == 0


def test_replace_rows_and_fields():
    s = _state(2)
    before = s.data.tobytes()
    s2 = s.replace(r=[0.01, -0.02], x=5.0, t=7.5)
    assert s.data.tobytes() == before  # the original is untouched
    assert s2.r.tolist() == [0.01, -0.02]
    assert s2.x.tolist() == [5.0, 5.0]
    assert s2.t == 7.5
    assert s2.step_index == s.step_index
    assert s2.params is s.params
    others = [k for k in range(F.COUNT) if k not in (F.R, F.X)]
    np.testing.assert_array_equal(s2.data[others], s.data[others])
    assert not s2.data.flags.writeable
    s3 = s.replace(step_index=0, data=np.zeros_like(s.data))
    assert s3.step_index == 0 and not s3.data.any()
    assert not s3.data.flags.writeable
    with pytest.raises(ValueError):
        s.replace(data=np.zeros((F.COUNT, 3)))


def test_views_match_rows():
    s = _state(4)
    assert np.array_equal(s.position, np.stack([s.x, s.y], axis=1))
    assert s.speed.tolist() == np.hypot(s.u, s.v).tolist()
    assert np.all((s.psi >= 0) & (s.psi < 2 * np.pi))
    assert s.autopilot.tolist() == [False, True]
    assert s.waypoint.tolist() == [0, 0]
    assert not s.done
    assert isinstance(s.params, ShipParams)
    assert "n_ships=2" in repr(s)


def test_row_layout_is_one_set_of_int_enums_read_by_compiled_code():
    from numba import njit

    from shiplab.core import layout

    assert ShipStatus is layout.ShipStatus and F is layout.F and C is layout.C
    for rows in (F, layout.K):  # rows 0 .. COUNT - 1, each named once
        assert [int(m) for m in rows if m is not rows.COUNT] == list(range(rows.COUNT))
    assert C.COUNT == C.COEF0 + C.N_COEF

    @njit
    def mark(d, i):  # an IntEnum member as an index, compared with and stored as a float
        if d[F.STATUS, i] == ShipStatus.SAILING:
            d[F.STATUS, i] = ShipStatus.COLLIDED
        return d[F.STATUS, i] + F.COUNT

    d = np.zeros((F.COUNT, 2))
    assert mark(d, 1) == ShipStatus.COLLIDED + F.COUNT
    assert d[F.STATUS].tolist() == [0.0, float(ShipStatus.COLLIDED)]
