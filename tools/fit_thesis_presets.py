"""Fit the thesis model's free coefficients of the shipped presets to their pilot cards.

The thesis model (``shiplab/models/thesis.py``) leaves three coefficients that no card or table
gives in SI units: the propeller coefficient ``prop_coef`` (K_pt), the rudder coefficient
``rudder_coef`` (K_rd) and the yaw damping ``yaw_damping_per_s`` (b_y).  Everything else is taken
from the pilot card and thesis table 5.1; ``drag_coef`` is left to the model, which derives it so
that full ahead holds the card's full-ahead speed.

The fit simulates, at the scenario step of 1 s, the two manoeuvres of the cards from a steady full
ahead run:

* turning circle: rudder hard over (35 deg starboard) at t = 0; advance and transfer where the
  heading has changed by 90 deg, tactical diameter (transfer) where it has changed by 180 deg,
  linearly interpolated between steps;
* crash stop: engine full astern at t = 0; time when the surge speed first reaches 0 and the head
  reach (distance along the original heading) at that moment, interpolated between steps;

and minimises the relative errors of advance, transfer, tactical diameter, stopping time and head
reach with ``scipy.optimize.least_squares`` over the logarithms of the three coefficients.  The time
and speed when the heading has changed by 360 deg are reported as checks only (the wheelhouse
poster's final time and speed; they are not on the pilot card).

Usage::

    python tools/fit_thesis_presets.py            # fit both presets and print the comparison
    python tools/fit_thesis_presets.py --write    # ... and write the coefficients to the YAML files
    python tools/fit_thesis_presets.py --ship lifeboat
    python tools/fit_thesis_presets.py --check    # no fit: compare the presets as they are
    python tools/fit_thesis_presets.py --reference midship   # turning figures of the midship point

``--write`` changes only the three coefficients; the figures quoted in the presets' ``notes`` and
the tolerances of ``tests/test_presets.py`` are updated by hand from the printed table.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import least_squares

import shiplab
from shiplab import presets
from shiplab.models.thesis import ThesisModel
from shiplab.scenario.schema import Scenario, ShipSpec
from shiplab.units import KNOT

SHIPS = ("oil_tanker", "lifeboat")
FREE = ("prop_coef", "rudder_coef", "yaw_damping_per_s")
FITTED = ("advance_m", "transfer_m", "tactical_diameter_m", "stop_time_s", "head_reach_m")
CHECKS = ("turn_360_time_s", "turn_360_speed_kn")
SIGNIFICANT = 4  # significant digits of the written coefficients
REFERENCES = ("pivot", "midship")
MISSED = 10.0  # residual of a figure the run never reaches (heading change or stop)
DATA_DIR = Path(__file__).resolve().parents[1] / "shiplab" / "presets" / "data"


def card_targets(card: dict[str, Any]) -> dict[str, float]:
    """The fitted figures (and checks, where the card has them) of a preset's ``pilot_card``."""
    tc = card["turning_circle"]
    stop = card["stopping"]["FAH_to_FAS"]
    out = {
        "advance_m": float(tc["advance_m"]),
        "transfer_m": float(tc["transfer_m"]),
        "tactical_diameter_m": float(tc["tactical_diameter_m"]),
        "stop_time_s": float(stop["time_s"]),
        "head_reach_m": float(stop["head_reach_m"]),
    }
    if tc.get("final_time_s") is not None:
        out["turn_360_time_s"] = float(tc["final_time_s"])
    if tc.get("final_speed_kn") is not None:
        out["turn_360_speed_kn"] = float(tc["final_speed_kn"])
    return out


def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _crossing(level: float, series: np.ndarray, *others: np.ndarray) -> list[float]:
    """``others`` where the increasing ``series`` first reaches ``level`` (interpolated)."""
    hit = np.nonzero(series >= level)[0]
    if hit.size == 0:
        return [math.nan] * len(others)
    k = int(hit[0])
    if k == 0:
        return [float(o[0]) for o in others]
    w = (level - series[k - 1]) / (series[k] - series[k - 1])
    return [float(o[k - 1] + w * (o[k] - o[k - 1])) for o in others]


def measure(
    preset: str,
    overrides: dict[str, float] | None = None,
    *,
    rudder_deg: float = 35.0,
    dt: float = 1.0,
    t_max: float | None = None,
    reference: str = "pivot",
) -> dict[str, float]:
    """Turning-circle and crash-stop figures of ``preset`` (with ``overrides``) from full ahead.

    Both runs start on heading 0 (north, x) at the preset's full-ahead speed and steady full-ahead
    revolutions.  Returns the figures of :data:`FITTED` and :data:`CHECKS` in metres, seconds and
    knots; a figure the run does not reach within ``t_max`` is NaN.

    ``reference`` is the point of the hull whose track is measured: ``"pivot"`` (the state's
    position, a third of the length behind the bow) or ``"midship"`` (half the length behind the
    bow, the point of the IMO definitions; it lies ``L/6`` behind the pivot point).
    """
    if reference not in REFERENCES:
        raise ValueError(f"reference must be one of {REFERENCES}, got {reference!r}")
    ship = presets.load(preset).ship
    ov = dict(overrides or {})
    length = float(ov.get("length_m", ship["length_m"]))
    aft = length * (0.5 - ThesisModel.bow_fraction) if reference == "midship" else 0.0
    speed_kn = float(ov.get("speed_max_kn", ship["speed_max_kn"]))
    u_max = speed_kn * KNOT
    if t_max is None:
        t_max = 100.0 * length / u_max
    spec = {"preset": preset, "position": (0.0, 0.0), "speed_kn": speed_kn, **ov}
    scenarios = [
        Scenario(name="turn", ships=[ShipSpec(id="turn", **spec)], simulation={"dt_s": dt}),
        Scenario(name="stop", ships=[ShipSpec(id="stop", **spec)], simulation={"dt_s": dt}),
    ]
    s = shiplab.make_state(scenarios)
    order = shiplab.Controls(rudder=[math.radians(rudder_deg), np.nan], engine=[np.nan, -1.0])
    t = [0.0]
    turn_x, turn_y, turn_h, turn_u = [-aft], [0.0], [0.0], [u_max]
    stop_x, stop_u = [0.0], [u_max]
    heading, psi = 0.0, 0.0
    sign = 1.0 if rudder_deg >= 0 else -1.0
    s = shiplab.step(s, order)
    while True:
        heading += sign * _wrap_pi(float(s.psi[0]) - psi)
        psi = float(s.psi[0])
        t.append(s.t)
        turn_x.append(float(s.x[0]) - aft * math.cos(psi))
        turn_y.append(sign * (float(s.y[0]) - aft * math.sin(psi)))
        turn_h.append(heading)
        turn_u.append(float(s.u[0]))
        stop_x.append(float(s.x[1]))
        stop_u.append(float(s.u[1]))
        if (heading >= 2.0 * math.pi and stop_u[-1] <= 0.0) or s.t >= t_max:
            break
        s = shiplab.step(s)
    ta, xa, ya, ha, ua = (np.asarray(v) for v in (t, turn_x, turn_y, turn_h, turn_u))
    xa = xa - xa[0]  # from the execute point
    advance, transfer = _crossing(0.5 * math.pi, ha, xa, ya)
    (tactical,) = _crossing(math.pi, ha, ya)
    t360, u360 = _crossing(2.0 * math.pi, ha, ta, ua)
    # time to stop: the surge speed falling through zero is the series -u rising through zero
    t_stop, reach = _crossing(0.0, -np.asarray(stop_u), ta, np.asarray(stop_x))
    return {
        "advance_m": advance,
        "transfer_m": transfer,
        "tactical_diameter_m": tactical,
        "stop_time_s": t_stop,
        "head_reach_m": reach,
        "turn_360_time_s": t360,
        "turn_360_speed_kn": u360 / KNOT,
    }


def relative_errors(sim: dict[str, float], card: dict[str, float], keys=FITTED) -> np.ndarray:
    """``sim / card - 1`` of ``keys`` (``MISSED`` where the run did not reach a figure)."""
    out = [sim[k] / card[k] - 1.0 if math.isfinite(sim[k]) else MISSED for k in keys]
    return np.asarray(out)


def round_sig(x: float, digits: int = SIGNIFICANT) -> float:
    """``x`` rounded to ``digits`` significant digits."""
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits - 1}e}")


@dataclass
class Fit:
    """Coefficients of one preset with its card figures and the simulated ones."""

    preset: str
    coefficients: dict[str, float]
    card: dict[str, float]
    simulated: dict[str, float]
    evaluations: int

    @property
    def errors_pct(self) -> dict[str, float]:
        return {k: 100.0 * (self.simulated[k] / v - 1.0) for k, v in self.card.items()}


def fit(preset: str, start: dict[str, float] | None = None, reference: str = "pivot") -> Fit:
    """Least-squares fit of :data:`FREE` to the relative errors of :data:`FITTED`.

    Starts from the preset's current coefficients (or ``start``); the written values are rounded to
    :data:`SIGNIFICANT` digits and the figures are those of the rounded coefficients.
    """
    p = presets.load(preset)
    card = card_targets(p.pilot_card)
    x0 = np.log([float((start or p.ship)[k]) for k in FREE])

    def residuals(logc: np.ndarray) -> np.ndarray:
        coef = dict(zip(FREE, np.exp(logc), strict=True))
        return relative_errors(measure(preset, coef, reference=reference), card)

    sol = least_squares(residuals, x0, diff_step=1e-3, xtol=1e-10, ftol=1e-12, gtol=1e-12)
    coef = {k: round_sig(float(v)) for k, v in zip(FREE, np.exp(sol.x), strict=True)}
    return Fit(preset, coef, card, measure(preset, coef, reference=reference), int(sol.nfev))


def check(preset: str, reference: str = "pivot") -> Fit:
    """The figures of ``preset`` as shipped (no fit)."""
    p = presets.load(preset)
    coef = {k: float(p.ship[k]) for k in FREE}
    return Fit(preset, coef, card_targets(p.pilot_card), measure(preset, reference=reference), 0)


def _fmt(v: float) -> str:
    return f"{v:.1f}" if abs(v) >= 100 else f"{v:.2f}"


def table(result: Fit) -> str:
    """The comparison of one preset: figure, card, simulated, error."""
    lines = [
        f"{result.preset}: " + ", ".join(f"{k} = {v:.4g}" for k, v in result.coefficients.items())
    ]
    lines.append(f"  {'figure':<22}{'card':>10}{'simulated':>12}{'error %':>10}")
    for k in (*FITTED, *CHECKS):
        sim = result.simulated[k]
        if k in result.card:
            ref = result.card[k]
            tag = "" if k in FITTED else "  (check, not fitted)"
            err = 100 * (sim / ref - 1)
            lines.append(f"  {k:<22}{_fmt(ref):>10}{_fmt(sim):>12}{err:>+10.1f}{tag}")
        else:
            lines.append(f"  {k:<22}{'-':>10}{_fmt(sim):>12}")
    return "\n".join(lines)


def _put(value: float, m: re.Match[str]) -> str:
    """The matched ``key: value`` with the new value, padded to keep a trailing comment's column."""
    new = f"{value:.{SIGNIFICANT}g}"
    width = len(m.group(2)) + len(m.group(3))
    return m.group(1) + (new.ljust(width - 1) + " " if m.group(3) else new)


def write_coefficients(preset: str, coef: dict[str, float], data_dir: Path = DATA_DIR) -> None:
    """Set the values of ``coef`` in the ``ship:`` block of the preset's YAML (keeps comments)."""
    path = data_dir / f"{preset}.yaml"
    text = path.read_text(encoding="utf-8")
    head, sep, rest = text.partition("\nship:\n")
    if not sep:
        raise ValueError(f"{path}: no top-level 'ship:' block")
    block_end = re.search(r"^\S", rest, flags=re.M)
    block, tail = (
        (rest[: block_end.start()], rest[block_end.start() :]) if block_end else (rest, "")
    )
    for key, value in coef.items():
        block, n = re.subn(
            rf"^(\s+{key}:\s*)([^\s#]+)( *)", partial(_put, value), block, flags=re.M
        )
        if n != 1:
            raise ValueError(f"{path}: expected one '{key}:' in the ship block, found {n}")
    path.write_text(head + sep + block + tail, encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ship", action="append", choices=SHIPS, help="preset to fit (default: all)")
    ap.add_argument(
        "--write", action="store_true", help="write the fitted coefficients to the YAML"
    )
    ap.add_argument("--check", action="store_true", help="no fit: compare the presets as shipped")
    ap.add_argument(
        "--reference",
        choices=REFERENCES,
        default="pivot",
        help="hull point whose track gives the turning figures (default: pivot, the state's x, y)",
    )
    args = ap.parse_args(argv)
    if args.write and args.check:
        ap.error("--write and --check exclude each other")
    for name in args.ship or SHIPS:
        result = check(name, args.reference) if args.check else fit(name, reference=args.reference)
        print(table(result))
        if not args.check:
            print(f"  ({result.evaluations} model evaluations)")
        if args.write:
            write_coefficients(name, result.coefficients)
            print(f"  wrote {', '.join(FREE)} to {DATA_DIR / (name + '.yaml')}")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
