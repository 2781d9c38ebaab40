"""viser's banner and "Server stopped" line kept off the caller's output, one thread at a time.

viser prints through rich's global console (``rich.print``): its banner in the thread that makes
the server, "Server stopped" in the server's own thread.  Instead of redirecting the process's
``sys.stdout`` (which two threads doing it at once leave pointing at a private buffer, so that
every later ``print`` of the process is lost), :func:`quiet_viser` mutes that console for the
calling thread during the block and for the threads started in it (the server's) for their
life: the console writes to ``sys.stdout`` as before from every other thread.  Nothing else of
the process changes.
"""

from __future__ import annotations

import io
import sys
import threading
import weakref
from collections.abc import Iterator
from contextlib import contextmanager
from typing import IO

__all__ = ["quiet_viser"]

_LOCAL = threading.local()
_MUTED: weakref.WeakSet[threading.Thread] = weakref.WeakSet()  # threads started in a block


class _PerThread:
    """The file of rich's console: ``sys.stdout``, or nothing in a thread inside the block.

    rich writes to a file's ``rich_proxied_file`` when it has one (its own proxies do this).
    """

    @property
    def rich_proxied_file(self) -> IO[str]:
        muted = getattr(_LOCAL, "depth", 0) or threading.current_thread() in _MUTED
        return io.StringIO() if muted else sys.stdout


_PROXY = _PerThread()


@contextmanager
def quiet_viser() -> Iterator[None]:
    """Mute rich's global console (viser's prints) here for the block.

    The threads the block starts (the server's) stay muted for their life.
    """
    import rich

    console = rich.get_console()
    if console._file is None:  # the default (stdout): route it through the proxy, once
        console.file = _PROXY  # type: ignore[assignment]
    before = set(threading.enumerate())
    _LOCAL.depth = getattr(_LOCAL, "depth", 0) + 1
    try:
        yield
    finally:
        _LOCAL.depth -= 1
        _MUTED.update(t for t in threading.enumerate() if t not in before)
