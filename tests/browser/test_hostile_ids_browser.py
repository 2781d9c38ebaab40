"""Hostile ship ids and scenario names never run script in a real browser (issue 17, finding 2).

The loader refuses ids with ``<>&"'``, but states built in code (``ShipParams`` directly, records
files) can still carry them, so every view escapes them. Each test builds a run whose ids are
markup, renders it the way a user would see it (the SVG ``_repr_html_`` of a state and of a
trajectory, the player's ship panel, the viser viewer) in Debian's headless Chromium, and checks
that no script ran (``window.__pwned`` stays undefined) and that the ids show literally.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from typing import Any

import pytest
from playwright.sync_api import sync_playwright

import shiplab
from shiplab.replay.readout import ship_readout
from shiplab.replay.static import StaticInfo
from shiplab.run.trajectory import Trajectory
from shiplab.viewer import serve
from shiplab.widgets.panel import info_html
from tests.helpers import in_own_thread

HOSTILE_IDS = (
    "<img src=x onerror=window.__pwned=1>",
    "</title></polygon><script>window.__pwned=1</script>",
)
HOSTILE_NAME = '<iframe srcdoc="<script>parent.__pwned=1</script>"></iframe>[x](javascript:1)'
SCRIPT_WAIT_S = 1.0  # time given to an onerror handler or an iframe to run


@pytest.fixture(scope="module")
def hostile() -> Trajectory:
    """A two-ship run whose ids and scenario name are markup (built past the loader)."""
    sc = (
        shiplab.ScenarioBuilder("hostile")
        .ship("a", preset="oil_tanker", position=(0, 0), heading_deg=0, speed_kn=12)
        .ship("b", preset="oil_tanker", position=(2000, 300), heading_deg=180, speed_kn=12)
        .build()
    )
    traj = shiplab.simulate(sc, steps=20)
    params = dataclasses.replace(traj.params, ids=HOSTILE_IDS, scenario_names=(HOSTILE_NAME,))
    states = tuple(s.replace(params=params) for s in traj.states)
    return Trajectory(states=states, scenarios=traj.scenarios)


def _with_page(chromium: tuple[str, list[str]], use: Callable[[Any], None]) -> None:
    def run() -> None:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium[0], args=chromium[1])
            try:
                use(browser.new_page(viewport={"width": 1280, "height": 720}))
            finally:
                browser.close()

    in_own_thread(run)


def _not_pwned(page: Any) -> None:
    time.sleep(SCRIPT_WAIT_S)
    assert page.evaluate("() => typeof window.__pwned") == "undefined", "a hostile id ran script"


def test_svg_reprs_show_hostile_ids_as_text(hostile, chromium):
    html = f"<html><body>{hostile._repr_html_()}{hostile.final._repr_html_()}</body></html>"

    def use(page: Any) -> None:
        page.set_content(html)
        _not_pwned(page)
        titles = page.evaluate(
            "() => [...document.querySelectorAll('title')].map(t => t.textContent)"
        )
        assert titles == [*HOSTILE_IDS, *HOSTILE_IDS]
        assert page.evaluate("() => document.querySelectorAll('script, img').length") == 0
        assert page.evaluate("() => document.querySelectorAll('svg').length") == 2

    _with_page(chromium, use)


def test_player_panel_shows_hostile_ids_as_text(hostile, chromium):
    static = StaticInfo.from_params(hostile.params, hostile.scenarios)
    state = hostile.final
    html = info_html(ship_readout(static, state.data, state.t, 0))

    def use(page: Any) -> None:
        page.set_content(f"<html><body>{html}</body></html>")
        _not_pwned(page)
        ship = page.locator("td[data-key='ship']").inner_text()
        closest = page.locator("td[data-key='dist_closest_ship_m']").inner_text()
        assert ship == static.labels[0]
        assert HOSTILE_IDS[1] in closest
        assert page.evaluate("() => document.querySelectorAll('script, img, iframe').length") == 0

    _with_page(chromium, use)


def test_viewer_shows_hostile_ids_as_text(hostile, chromium):
    viewer = serve(hostile, speed="1x")

    def use(page: Any) -> None:
        page.goto(viewer.url)
        page.wait_for_selector("canvas", timeout=30_000)
        page.wait_for_function(
            "() => document.body.innerText.includes('closest ship')", timeout=30_000
        )
        for i in (0, 1):  # each ship's readout: its own id and its closest ship's
            viewer.select(i)
            other = viewer.static.labels[1 - i]
            page.wait_for_function(
                "([own, other]) => document.body.innerText.includes(own)"
                " && document.body.innerText.includes(other + ' ')",
                arg=[viewer.static.labels[i], other],
                timeout=20_000,
            )
        _not_pwned(page)
        assert page.evaluate("() => document.querySelectorAll('iframe, script[src=x]').length") == 0
        assert page.evaluate("() => document.querySelectorAll('img[src=x]').length") == 0

    try:
        _with_page(chromium, use)
    finally:
        viewer.stop()


def test_exported_html_shows_hostile_ids_as_text(hostile, chromium, tmp_path):
    from shiplab.viewer import export_html

    out = export_html(hostile, tmp_path / "hostile.html", max_frames=5)
    text = out.read_text(encoding="utf-8")
    assert "<script>window.__pwned" not in text and "<img src=x" not in text

    def use(page: Any) -> None:
        page.goto(out.as_uri())
        page.wait_for_selector("canvas", timeout=30_000)
        _not_pwned(page)

    _with_page(chromium, use)
