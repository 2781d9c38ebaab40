"""viser's prints are muted without redirecting the process's stdout (issue 32: two threads'
redirects once left sys.stdout on a private buffer, and every later print was lost)."""

from __future__ import annotations

import sys
import threading

import pytest

from shiplab.viewer.quiet import quiet_viser


def test_servers_made_and_stopped_in_threads_leave_stdout_alone(
    capfd: pytest.CaptureFixture[str],
) -> None:
    import viser  # the viewer extra, installed by scripts/test.sh

    stdout = sys.stdout
    errors: list[BaseException] = []

    def work() -> None:
        try:
            with quiet_viser():
                server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
            with quiet_viser():
                server.stop()
        except BaseException as exc:  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=work) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not errors and not any(t.is_alive() for t in threads)
    assert sys.stdout is stdout
    print("still heard")
    out = capfd.readouterr().out
    assert "still heard" in out
    assert "viser" not in out and "Server stopped" not in out  # banner and stop line muted


def test_other_threads_are_heard_while_one_is_quiet(capfd: pytest.CaptureFixture[str]) -> None:
    import rich

    inside = threading.Event()
    done = threading.Event()

    def loud() -> None:
        inside.wait(10)
        rich.print("from another thread")
        done.set()

    t = threading.Thread(target=loud)
    t.start()
    with quiet_viser():
        rich.print("muted here")
        inside.set()
        done.wait(10)
    t.join(10)
    out = capfd.readouterr().out
    assert "from another thread" in out and "muted here" not in out
