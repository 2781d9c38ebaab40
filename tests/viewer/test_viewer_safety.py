"""The viewer's readout: thread-safe and escaped (issue 17, findings 2 and 7)."""

from __future__ import annotations

import threading

import shiplab
from shiplab.viewer import serve
from shiplab.viewer.readout import markdown_text, readout_markdown

LOCK_WAIT_S = 0.3  # how long info() must stay blocked while another thread holds the lock


def _live() -> shiplab.Scenario:
    return (
        shiplab.ScenarioBuilder("live")
        .ship("a", preset="lifeboat", position=(0, 0), heading_deg=0, speed_kn=5)
        .ship("b", preset="lifeboat", position=(300, 50), heading_deg=180, speed_kn=5)
        .build()
    )


def test_info_reads_the_timeline_under_the_lock():
    with serve(_live(), speed="max") as v:
        v.step()
        done = threading.Event()
        with v._lock:  # as order() or reset() hold it while they branch the timeline
            th = threading.Thread(target=lambda: (v.info(), done.set()))
            th.start()
            assert not done.wait(LOCK_WAIT_S), "info() read the timeline without the lock"
        th.join(10)
        assert done.is_set()


def test_info_survives_concurrent_orders_and_resets():
    errors: list[BaseException] = []
    with serve(_live(), speed="max") as v:
        for _ in range(5):
            v.step()
        stop = threading.Event()

        def read() -> None:
            try:
                while not stop.is_set():
                    v.info()
            except BaseException as exc:
                errors.append(exc)
                stop.set()

        th = threading.Thread(target=read)
        th.start()
        try:
            for k in range(60):
                v.seek(2.0 * (k % 5))
                v.order("a", rudder_deg=10.0)
                v.step()
                if k % 7 == 0:
                    v.reset()
        finally:
            stop.set()
            th.join(10)
    assert not errors, errors


def test_readout_markdown_escapes_every_string():
    hostile = "<img src=x onerror=alert(1)>|**b**[l](javascript:x)"
    with serve(_live(), speed="max") as v:
        r = {**v.info(), "ship": hostile, "closest_ship": hostile, "status": "<b>sailing</b>"}
    text = readout_markdown(r)
    for raw in ("<", ">", "**b**", "[l]"):
        assert raw not in text.replace("**&#", "")
    assert text.count(markdown_text(hostile)) == 2
    assert markdown_text("own ship 1") == "own ship 1"
