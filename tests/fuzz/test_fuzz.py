"""Fuzz suite (issue 17): seeded mutations of scenario YAML, GeoJSON, map images and records.

Every input must end in success or a located error (a :class:`ScenarioError`, a
:class:`RecordsError`, or a ``ValueError`` naming the file), never another exception, a hang
(per-input timeout) or a run that goes NaN (a loaded scenario is stepped a few times: its states
must stay finite, or the step refuses them naming the ship).

CI runs a few hundred inputs (``SHIPLAB_FUZZ_N``, default 240); a long run::

    python tests/fuzz/run.py --n 10000
"""

from __future__ import annotations

import collections
import io
import json
import os
import random
import signal
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

TIMEOUT_S = 10
STEPS = 5

_BASE_SCENARIO = """\
scenarios:
  pair:
    ships:
      - {id: own, preset: oil_tanker, position: [0, 0], heading_deg: 10, speed_kn: 12,
         destination: [7000, 0], autopilot: true, mass_t: 300000, rpm_max: 90}
      - id: other
        preset: lifeboat
        position: [3000, 30]
        heading_deg: 180
        waypoints: [[1000, 0], [500, 500]]
        orders: [{at_s: 2, rudder_deg: 20}]
        sensors: {lidar: {n_beams: 8}, camera: true}
map: {scale: 0.1, size: [800, 600], offset: [-1000, -1000]}
land:
  - [[3000, 1000], [3200, 1000], [3200, 1300]]
  - {file: land.geojson}
simulation: {dt_s: 1.0, max_steps: 100, seed: 0, land_range_m: 2000}
"""
_GEOJSON = {
    "type": "FeatureCollection",
    "features": [
        {
            "type": "Feature",
            "properties": {},
            "geometry": {
                "type": "Polygon",
                "coordinates": [[[4000, 2000], [4200, 2000], [4200, 2300], [4000, 2000]]],
            },
        }
    ],
}
_VALUES = [
    "1e308",
    "-1e308",
    "1e-300",
    "0",
    "-1",
    "nan",
    ".inf",
    "-.inf",
    "true",
    "null",
    "''",
    "[]",
    "{}",
    "~",
    "1e15",
    "99999999999999999999",
    "-0.0",
    "'x'",
    "&a [1]",
    "*a",
    "!!binary aGk=",
    "!!python/object:os.system",
    "[[[[[[[[1]]]]]]]]",
    "2020-01-01",
    "0x1F",
    "1_000",
    "'<script>'",
    "/dev/zero",
    '"' + "x" * 5000 + '"',
    "9" * 400,  # an integer too large for a float (issue 32)
    "'../../escape'",
    "'/abs/dir'",
]

#: Hostile ``weights:`` of a ship (issue 32): devices, a FIFO, a folder, nothing.
_WEIGHTS = ["/dev/zero", "/dev/stdin", "pipe", "missing.json", ".", "/", "big.json"]


class _Timeout(Exception):
    pass


@contextmanager
def _deadline(seconds: int) -> Iterator[None]:
    def fire(signum: int, frame: object) -> None:
        raise _Timeout

    old = signal.signal(signal.SIGALRM, fire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def _mutate_text(text: str, rng: random.Random) -> str:
    """One to three mutations of a YAML or JSON text: values, keys, bytes, nesting, aliases."""
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(8)
        tokens = text.split(" ")
        if kind <= 2 and len(tokens) > 1:  # replace a token by a hostile value
            k = rng.randrange(len(tokens))
            tail = "," if tokens[k].endswith(",") else ("]" if tokens[k].endswith("]") else "")
            tokens[k] = rng.choice(_VALUES) + tail
            text = " ".join(tokens)
        elif kind == 3:  # delete a line
            lines = text.splitlines()
            if lines:
                del lines[rng.randrange(len(lines))]
            text = "\n".join(lines)
        elif kind == 4:  # duplicate a line
            lines = text.splitlines()
            if lines:
                k = rng.randrange(len(lines))
                lines.insert(k, lines[k])
            text = "\n".join(lines)
        elif kind == 5 and text:  # flip characters
            chars = list(text)
            for _ in range(rng.randint(1, 5)):
                chars[rng.randrange(len(chars))] = chr(
                    rng.choice([0, 9, 10, 34, 39, 58, 91, 93, *list(range(32, 127))])
                )
            text = "".join(chars)
        elif kind == 6:  # deep nesting
            depth = rng.choice([50, 70, 1500, 20_000])
            text += "\nzz: " + "[" * depth + "]" * rng.choice([0, depth])
        else:  # an alias bomb
            levels = rng.randint(3, 9)
            bomb = ['b0: &b0 ["l","l","l","l","l","l","l","l","l"]']
            bomb += [
                f"b{k}: &b{k} [" + ",".join([f"*b{k - 1}"] * 9) + "]" for k in range(1, levels)
            ]
            text = "\n".join(bomb) + "\n" + text + f"\nzz: *b{levels - 1}\n"
    return text


def _image_bytes(rng: random.Random) -> bytes:
    from PIL import Image

    from shiplab.world.raster import make_archipelago_image

    kind = rng.randrange(4)
    if kind == 0:  # a small valid map, maybe with stray colours
        img = make_archipelago_image(80, 60, seed=rng.randrange(100))
        if rng.random() < 0.5:
            img[rng.randrange(60), rng.randrange(80)] = [rng.randrange(256) for _ in range(3)]
        out = io.BytesIO()
        Image.fromarray(img).save(out, format="PNG")
        data = out.getvalue()
    elif kind == 1:  # a bomb: small file, many pixels
        out = io.BytesIO()
        side = rng.choice([8000, 12000, 30000])
        Image.new("1", (side, side)).save(out, format="PNG")
        data = out.getvalue()
    else:  # a valid PNG with flipped bytes, or a truncated one
        out = io.BytesIO()
        Image.fromarray(make_archipelago_image(40, 30, seed=1)).save(out, format="PNG")
        data = bytearray(out.getvalue())
        if kind == 2:
            for _ in range(rng.randint(1, 20)):
                data[rng.randrange(len(data))] = rng.randrange(256)
        else:
            data = data[: rng.randrange(len(data))]
        data = bytes(data)
    return data


def _check_run(scenarios: dict[str, object]) -> None:
    """Step each loaded scenario a few times: finite states or a located refusal."""
    import shiplab

    for sc in scenarios.values():
        state = shiplab.make_state(sc)  # type: ignore[arg-type]
        for _ in range(STEPS):
            state = shiplab.step(state, None)
            rows = state.data[:6]
            assert np.isfinite(rows).all(), "a NaN run"


_GRID_BOMB: list[bytes] = []


def _grid_bomb() -> bytes:
    """A few kB of .npz that would expand to 40 MB (issue 32), made once."""
    if not _GRID_BOMB:
        out = io.BytesIO()
        np.savez_compressed(out, x_m=np.zeros(5_000_000), y_m=[0.0, 1.0], depth_m=[[1.0, 1.0]])
        _GRID_BOMB.append(out.getvalue())
    return _GRID_BOMB[0]


def _scenario_case(rng: random.Random, folder: Path) -> Path:
    text = _BASE_SCENARIO
    geo = json.dumps(_GEOJSON, indent=1)
    target = rng.randrange(12)
    if target == 10:  # a hostile weights file of an agent
        weights = rng.choice(_WEIGHTS)
        if weights == "pipe":
            os.mkfifo(folder / "pipe")
        elif weights == "big.json":
            with (folder / "big.json").open("wb") as f:
                f.truncate(300 * 2**20)  # sparse, over the limit
        agent = rng.choice(["colreg", "velocity_obstacle", "random", "sb3", "rllib"])
        text = text.replace("rpm_max: 90}", f"rpm_max: 90, agent: {agent}, weights: '{weights}'}}")
    elif target == 11:  # a grid that expands too far, or a hostile grid path
        (folder / "bomb.npz").write_bytes(_grid_bomb())
        grid = rng.choice(["bomb.npz", "/dev/zero", "missing.npz", "."])
        text += f"environment: {{depth_m: {{file: '{grid}'}}}}\n"
    elif target < 6:
        text = _mutate_text(text, rng)
    elif target < 8:
        geo = _mutate_text(geo, rng) if rng.random() < 0.7 else "[" * rng.choice([50, 100_000])
    else:
        (folder / "map.png").write_bytes(_image_bytes(rng))
        text = text.replace(
            "map: {scale: 0.1, size: [800, 600], offset: [-1000, -1000]}",
            "map: {image: map.png, scale: 0.01, offset: [-1000, -1000]}",
        )
    (folder / "land.geojson").write_text(geo)
    path = folder / "s.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return path


_RECORDS_CSV: list[str] = []


def _records_text() -> str:
    if not _RECORDS_CSV:
        import shiplab

        sc = (
            shiplab.ScenarioBuilder("r")
            .ship("a", preset="lifeboat", position=(0, 0), speed_kn=5)
            .ship("b", preset="lifeboat", position=(0, 200), speed_kn=5)
            .build()
        )
        out = io.StringIO()
        df = shiplab.simulate(sc, 8).to_dataframe()
        df.to_csv(out, index=False)
        _RECORDS_CSV.append(out.getvalue())
    return _RECORDS_CSV[0]


def _records_case(rng: random.Random, folder: Path) -> Path:
    lines = _records_text().splitlines()
    header, rows = lines[0].split(","), [line.split(",") for line in lines[1:]]
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(6)
        if kind == 0:  # a hostile cell
            r = rng.randrange(len(rows))
            c = rng.randrange(len(rows[r]))
            rows[r][c] = rng.choice(["maybe", "", "nan", "inf", "-1", "1e308", "x", "1.5", "True"])
        elif kind == 1:  # a duplicated row
            rows.insert(rng.randrange(len(rows)), list(rng.choice(rows)))
        elif kind == 2:  # a dropped column
            c = rng.randrange(len(header))
            header.pop(c)
            rows = [row[:c] + row[c + 1 :] for row in rows]
        elif kind == 3:  # one column set to a constant (all step 0, one ship id)
            c = rng.randrange(len(header))
            value = rng.choice(["0", "a", "True", ""])
            rows = [[*row[:c], value, *row[c + 1 :]] for row in rows]
        elif kind == 4:  # shuffled rows
            rng.shuffle(rows)
        elif rows:  # a ragged row
            rows[rng.randrange(len(rows))].append("extra")
    path = folder / ("r.csv" if rng.random() < 0.8 else "r.parquet")
    text = "\n".join([",".join(header)] + [",".join(row) for row in rows]) + "\n"
    if path.suffix == ".csv":
        path.write_text(text)
    else:
        import pandas as pd

        try:
            pd.read_csv(io.StringIO(text), dtype=str).to_parquet(path, index=False)
        except Exception:
            path = folder / "r.csv"
            path.write_text(text)
    return path


def _one(rng: random.Random, folder: Path) -> str:
    """Run one fuzzed input; its outcome: ``ok``, ``clean``, ``crash:...``, ``hang`` or ``nan``."""
    from shiplab.analysis.records import RecordsError, load_records
    from shiplab.replay.records import frames_from_records
    from shiplab.scenario import ScenarioError, load_scenarios

    records = rng.random() < 0.25
    path = _records_case(rng, folder) if records else _scenario_case(rng, folder)
    try:
        with _deadline(TIMEOUT_S), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            if records:
                frames_from_records(load_records(path), str(path))
            else:
                _check_run(load_scenarios(path))
        return "ok"
    except _Timeout:
        return "hang"
    except AssertionError:
        return "nan"
    except (ScenarioError, RecordsError):
        return "clean"
    except ValueError as exc:  # located: names the file or the ship
        text = str(exc)
        if str(path) in text or "ship '" in text:
            return "clean"
        return f"crash:ValueError:{text[:80]}"
    except Exception as exc:
        return f"crash:{type(exc).__name__}:{str(exc)[:80]}"


def run_fuzz(n: int, seed: int = 0, report: Callable[[str], None] | None = None) -> dict[str, int]:
    """Run ``n`` fuzzed inputs from ``seed``; the outcome counts."""
    counts: collections.Counter[str] = collections.Counter()
    for k in range(n):
        rng = random.Random(seed * 1_000_003 + k)
        with tempfile.TemporaryDirectory() as tmp:
            outcome = _one(rng, Path(tmp))
        counts[outcome if not outcome.startswith("crash") else "crash"] += 1
        if outcome.startswith("crash") and report is not None:
            report(f"input {k}: {outcome}")
    return dict(counts)


def test_fuzz_inputs_end_in_success_or_a_located_error():
    n = int(os.environ.get("SHIPLAB_FUZZ_N", "240"))
    crashes: list[str] = []
    counts = run_fuzz(n, seed=int(os.environ.get("SHIPLAB_FUZZ_SEED", "0")), report=crashes.append)
    print("fuzz:", n, "inputs", counts)
    assert counts.get("crash", 0) == 0, crashes[:10]
    assert counts.get("hang", 0) == 0 and counts.get("nan", 0) == 0, counts
    assert counts.get("ok", 0) > 0 and counts.get("clean", 0) > 0, counts


if __name__ == "__main__":
    n = int(os.environ.get("SHIPLAB_FUZZ_N", "5000"))
    found = run_fuzz(n, seed=int(os.environ.get("SHIPLAB_FUZZ_SEED", "0")), report=print)
    print(f"{n} inputs: {found}")
    sys.exit(1 if found.get("crash") or found.get("hang") or found.get("nan") else 0)
