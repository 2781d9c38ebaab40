"""The player's map module on its own in Chromium: the graticule and the replay ship's style.

No JupyterLab: the page loads ``shiplab/widgets/static/player.js`` with a stand-in for the
widget model (the traits the module reads, and its frames message), fed the scene and frames
the kernel side makes (:class:`~shiplab.widgets.player.Player`'s canvas). The checks read the
pixels: a parallel of the graticule drawn where the view projects its latitude, its label
drawn, and the replay ship hollow (water inside, its grey edge around) beside the own ship
filled with its palette colour.
"""

from __future__ import annotations

import base64
import io
import json
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image
from playwright.sync_api import sync_playwright

import shiplab
from shiplab.core.palette import WATER_COLOUR, ship_colour
from shiplab.widgets import Player
from shiplab.widgets.scene import frame_bytes
from tests.helpers import in_own_thread, on_the_earth

ROOT = Path(__file__).resolve().parents[2]
JS = ROOT / "shiplab" / "widgets" / "static" / "player.js"
LAT0, LON0 = 40.7, -74.0
GRATICULE_RGB = np.array([0x5A, 0x71, 0x89], float)  # player.js GRATICULE_COLOUR
REPLAY_RGB = np.array([0x6B, 0x7B, 0x8C], float)  # player.js REPLAY_EDGE

HARNESS = """<html><body><div id="map"></div><script type="module">
const state = %(state)s;
const handlers = {};
const model = {
  get: (k) => state[k], set: (k, v) => { state[k] = v; }, save_changes() {},
  on: (ev, cb) => { (handlers[ev] = handlers[ev] || []).push(cb); }, send: () => {},
};
%(module)s
render({ model, el: document.getElementById("map") });
const raw = Uint8Array.from(atob("%(frames)s"), (c) => c.charCodeAt(0));
for (const cb of handlers["msg:custom"])
  cb({ type: "frames", start: 0, count: %(count)d, top: %(count)d - 1, end: %(count)d - 1 },
     [new DataView(raw.buffer)]);
window.__ready = true;
</script></body></html>"""


def _hex(c: str) -> np.ndarray:
    return np.array([int(c[i : i + 2], 16) for i in (1, 3, 5)], float)


def _page_html(player: Player) -> str:
    canvas = player.canvas
    tl = player.timeline
    n = tl.n_frames
    state = {
        "scene": canvas.scene,
        "top": n - 1,
        "index": 0,
        "view": dict(canvas.view),
        "speed": 1.0,
        "max_rate": 100.0,
        "live": False,
        "selected": 0,
        "follow": False,
        "sensors": True,
        "playing": False,
    }
    module = JS.read_text().replace("export default { render };", "")
    frames = base64.b64encode(frame_bytes(tl.window(0, n))).decode()
    return HARNESS % {"state": json.dumps(state), "module": module, "frames": frames, "count": n}


def test_player_draws_the_graticule_and_a_hollow_replay_ship(
    chromium: tuple[str, list[str]], artefacts: Path
):
    sc = (
        shiplab.ScenarioBuilder("ny")
        .ship("own", preset="oil_tanker", position=(0, 0), heading_deg=90, speed_kn=6)
        .build()
    )
    geo = on_the_earth(sc, LAT0, LON0, replay_at=(600.0, 0.0))
    player = Player(geo)
    player.canvas.view = {"cx": 300.0, "cy": 0.0, "span": 1500.0}  # 1.5 km across: tankers large
    html = _page_html(player)
    scene = player.canvas.scene
    shot: dict[str, Any] = {}

    def run() -> None:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium[0], args=chromium[1])
            try:
                page = browser.new_page(viewport={"width": 1000, "height": 800})
                errors: list[str] = []
                page.on("pageerror", lambda e: errors.append(str(e)))
                page.set_content(html)
                page.wait_for_function("() => window.__ready === true", timeout=20_000)
                c = page.locator("canvas.shiplab-map").first
                page.wait_for_function("(c) => Number(c.dataset.draws) > 0", arg=c.element_handle())
                shot["step"] = c.get_attribute("data-graticule")
                png = c.screenshot(path=str(artefacts / "player_graticule.png"))
                shot["img"] = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), float)
                shot["errors"] = errors
            finally:
                browser.close()

    in_own_thread(run)
    assert shot["errors"] == []
    img = shot["img"]
    h, w, _ = img.shape
    view = player.canvas.view
    s = w / view["span"]

    def project(x: float, y: float) -> tuple[int, int]:
        return round(w / 2 + (y - view["cy"]) * s), round(h / 2 - (x - view["cx"]) * s)

    # 1.5 km over 640 px: 2.3 m/px; the finest step with lines 90 px (210 m) apart is 0.2'
    # (370 m between parallels, 281 m between meridians at 40.7 N)
    assert shot["step"] == "0.2"
    level = next(lv for lv in scene["graticule"] if lv["step_min"] == 0.2)
    # the origin's parallel, 40°42'N, crosses the central meridian at x = 0 (LocalFrame about
    # it): its row, a quarter of the way across (clear of ships), is darkened towards the
    # graticule colour (a 1 px line at 55 % over water, spread over two rows by antialiasing)
    u, v = project(0.0, -0.25 * view["span"])
    water_rgb = _hex(WATER_COLOUR)
    towards = GRATICULE_RGB - water_rgb
    shade = max(float((img[r, u] - water_rgb) @ towards / (towards @ towards)) for r in (v - 1, v))
    assert 0.2 < shade < 0.7, shade
    assert np.linalg.norm(img[v - 8, u] - water_rgb) < 25  # water just off the line
    assert any(line["label"] == "40°42.0'N" for line in level["lat"])  # decimal minutes
    # the own ship (index 0) filled in its palette colour; the replay ship hollow: water at its
    # centre, its grey edge within half a beam of it
    for i, x in ((0, 0.0), (1, 600.0)):
        mid_u, mid_v = project(x, 0.0)  # heading east: bow L/3 to the right, stern 2L/3 left
        hull = img[mid_v, mid_u - 40 : mid_u + 20]
        if i == 0:
            assert (np.linalg.norm(hull - _hex(ship_colour(0)), axis=-1) < 30).mean() > 0.8
        else:
            assert (np.linalg.norm(hull - _hex(WATER_COLOUR), axis=-1) < 25).mean() > 0.8
            # across the hull: two edge crossings, each at least half-way from water to grey
            # (a 1.5 px line, antialiased)
            edge = img[mid_v - 12 : mid_v + 13, mid_u - 20]
            grey = REPLAY_RGB - water_rgb
            shade = (edge - water_rgb) @ grey / (grey @ grey)
            above, below = shade[:12], shade[13:]
            assert above.max() > 0.5 and below.max() > 0.5, shade.round(2)
