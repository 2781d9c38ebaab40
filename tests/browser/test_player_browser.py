"""The Player in a real browser: JupyterLab runs the quickstart notebook in headless Chromium, the
test presses play, drags the time slider and picks a ship, and checks that the map image changes
and that the panel shows that ship's values at that time (issue 6).

The expected values come from an independent headless run of the same scenario file: the notebook
branches its player live at t = 200 s with the autopilots, which re-steps bit for bit the same
states as :func:`shiplab.simulate`.
"""

from __future__ import annotations

import io
import math
import time
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

import shiplab

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = "01_quickstart.ipynb"
TIMEOUT_MS = 40_000
MIN_CHANGED_PIXELS = 30  # ships of 235 m and their wakes move by several pixels
PLAY_S = 1.5

ALL_RUN = """(nb) => {
  const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
  const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
  if (!k || k.status !== 'idle' || w.title.label !== nb) return false;
  const cells = w.content.widgets.filter(c => c.model.type === 'code');
  return cells.length > 0 && cells.every(c => c.model.executionCount !== null);
}"""
ERRORS = """() => {
  const w = window.jupyterapp.shell.currentWidget;
  return w.content.widgets.filter(c => c.model.type === 'code')
    .flatMap(c => c.model.outputs.toJSON()).filter(o => o.output_type === 'error')
    .map(o => o.ename + ': ' + o.evalue);
}"""
KERNEL_IDLE = """() => {
  const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  return k.status === 'idle';
}"""
COUNT_FRAMES = """(img) => {
  window.__frames = 0;
  new MutationObserver(() => { window.__frames += 1; })
    .observe(img, {attributes: true, attributeFilter: ['src']});
}"""


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int16)


def _changed(a: bytes, b: bytes) -> int:
    pa, pb = _pixels(a), _pixels(b)
    h, w = min(pa.shape[0], pb.shape[0]), min(pa.shape[1], pb.shape[1])
    return int(np.count_nonzero(np.abs(pa[:h, :w] - pb[:h, :w]).sum(axis=-1) > 30))


def _cell(player: Any, key: str) -> str:
    return str(player.locator(f'td[data-key="{key}"]').inner_text()).strip()


def _expect_panel(player: Any, state: shiplab.SimState, i: int, page: Any) -> None:
    """Wait until the panel shows ship ``i`` of ``state`` in the panel's formats."""
    want = {
        "ship": state.params.ids[i],
        "t": f"{state.t:.1f} s",
        "x": f"{state.x[i]:.1f} m",
        "y": f"{state.y[i]:.1f} m",
        "speed_kn": f"{math.hypot(state.u[i], state.v[i]) * 3600 / 1852:.2f} kn",
        "heading_deg": f"{math.degrees(state.psi[i]) % 360:.1f} deg",
        "rpm": f"{state.n[i] * 60:.1f} rpm",
    }
    deadline = time.monotonic() + 20.0
    while True:
        got = {k: _cell(player, k) for k in want}
        if got == want or time.monotonic() > deadline:
            break
        page.wait_for_timeout(100)
    assert got == want


def test_player_plays_scrubs_and_shows_the_panel(
    browser: Any, lab_url: str, artefacts: Path
) -> None:
    t_start = time.monotonic()
    scenario = shiplab.load_scenario(ROOT / "scenarios" / "crossing_right.yaml")
    page = browser.new_page(viewport={"width": 1400, "height": 1100})
    try:
        page.goto(f"{lab_url}/lab/tree/notebooks/{NOTEBOOK}?reset")
        page.wait_for_function(
            "(nb) => { const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
            " const k = w && w.sessionContext && w.sessionContext.session &&"
            " w.sessionContext.session.kernel; return !!k && k.status === 'idle' &&"
            " w.title.label === nb; }",
            arg=NOTEBOOK,
            timeout=TIMEOUT_MS,
        )
        t_open = time.monotonic()
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        page.wait_for_function(ALL_RUN, arg=NOTEBOOK, timeout=TIMEOUT_MS, polling=250)
        t_run = time.monotonic()
        print(f"notebook open + kernel {t_open - t_start:.1f} s, run all {t_run - t_open:.1f} s")
        assert page.evaluate(ERRORS) == []
        player = page.locator(".shiplab-player").first
        img = player.locator("img.shiplab-map")
        img.wait_for(timeout=TIMEOUT_MS)
        player.scroll_into_view_if_needed()
        clock = player.locator(".shiplab-clock")
        # after the notebook: branched live, at step 300 (t = 300 s), 'own' selected
        page.wait_for_function(KERNEL_IDLE, timeout=TIMEOUT_MS)
        assert clock.inner_text().strip() == "t = 300.0 s"
        # the clock label is not clipped, the jump box follows it, the telegraph reads as on a
        # bridge (issue 12)
        assert clock.evaluate("e => e.scrollWidth <= e.clientWidth")
        jump = player.locator(".widget-text input").first
        assert float(jump.input_value()) == 300.0
        for label in ("Full astern", "Half astern", "Stop", "Half ahead", "Full ahead",
                      "Port 35", "Midships", "Stbd 35"):  # fmt: skip
            button = player.locator("button", has_text=label).first
            assert button.is_visible()
            assert button.evaluate("e => e.scrollWidth <= e.clientWidth"), label
        page.screenshot(path=str(artefacts / "01_notebook_run.png"))
        before = img.screenshot(path=str(artefacts / "02_map_before_play.png"))

        # --- play for a while, then pause (the Play widget's first button toggles)
        page.evaluate(COUNT_FRAMES, img.element_handle())
        play = player.locator(".widget-play button").first
        play.click()
        page.wait_for_timeout(PLAY_S * 1000)
        play.click()
        frames = int(page.evaluate("() => window.__frames"))
        page.wait_for_function(KERNEL_IDLE, timeout=TIMEOUT_MS)
        page.wait_for_timeout(300)
        print(f"browser frames while playing: {frames} in {PLAY_S} s = {frames / PLAY_S:.1f} fps")
        assert clock.inner_text().strip() != "t = 300.0 s"
        after = img.screenshot(path=str(artefacts / "03_map_after_play.png"))
        assert frames >= 3
        assert _changed(before, after) > MIN_CHANGED_PIXELS

        # --- drag the time slider back to about a fifth of the horizon (recorded history)
        track = player.locator(".shiplab-time .noUi-target").first
        handle = player.locator(".shiplab-time .noUi-handle").first
        tb, hb = track.bounding_box(), handle.bounding_box()
        assert tb is not None and hb is not None
        y = hb["y"] + hb["height"] / 2
        page.mouse.move(hb["x"] + hb["width"] / 2, y)
        page.mouse.down()
        page.mouse.move(tb["x"] + 0.2 * tb["width"], y, steps=8)
        page.mouse.up()
        page.wait_for_function(KERNEL_IDLE, timeout=TIMEOUT_MS)
        k = int(player.locator(".shiplab-time .widget-readout").inner_text().strip())
        assert 0 < k < 300
        ref = shiplab.simulate(scenario, steps=k)
        own = ref.params.index_of("own")
        _expect_panel(player, ref[k], own, page)
        dragged = img.screenshot(path=str(artefacts / "04_map_after_drag.png"))
        assert _changed(after, dragged) > MIN_CHANGED_PIXELS

        # --- pick the other ship in the panel
        player.locator(".shiplab-ships button", has_text="target").click()
        page.wait_for_function(KERNEL_IDLE, timeout=TIMEOUT_MS)
        _expect_panel(player, ref[k], ref.params.index_of("target"), page)
        selected = img.screenshot(path=str(artefacts / "05_map_target_selected.png"))
        assert _changed(dragged, selected) > 0  # the highlight moved to the other ship
        page.screenshot(path=str(artefacts / "06_page_end.png"))
    finally:
        page.close()
    print(f"browser test: {time.monotonic() - t_start:.1f} s; screenshots in {artefacts}")
