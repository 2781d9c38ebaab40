"""Where shiplab keeps what it computes once: compiled kernels and cut coastlines.

One root for both, the user's cache folder (``platformdirs.user_cache_dir("shiplab")``, which
honours ``XDG_CACHE_HOME`` on Linux), or ``SHIPLAB_CACHE`` when set:

* ``<root>/numba``: numba's on-disk cache of the compiled kernels (``cache=True``), unless
  ``NUMBA_CACHE_DIR`` is set, which wins.  numba would otherwise write ``__pycache__`` folders
  beside the package's sources, inside ``site-packages``: a read-only install cannot cache at
  all, and a folder left there by one install (``pip install .``) shadows the next
  (``pip install -e .``), since a ``__pycache__``-only folder imports as a namespace package.
* ``<root>/coast``: coastlines cut from the whole-world data (:mod:`shiplab.geo.coastline`).

:func:`configure_numba` runs when ``shiplab`` is imported, before any kernel is defined (numba
picks a function's cache folder when it is decorated).  It also sets ``NUMBA_CACHE_DIR`` in
``os.environ`` when it was unset, so that worker processes (joblib, Ray, Dask) started from this
one share the folder.

Examples:
    >>> import os, shiplab
    >>> from shiplab.core.cache import numba_cache_dir
    >>> numba_cache_dir() == os.environ["NUMBA_CACHE_DIR"]
    True
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["cache_root", "configure_numba", "numba_cache_dir"]


def cache_root() -> Path:
    """The folder of shiplab's caches: ``SHIPLAB_CACHE``, else the user's cache folder."""
    root = os.environ.get("SHIPLAB_CACHE")
    if root:
        return Path(root)
    import platformdirs

    return Path(platformdirs.user_cache_dir("shiplab"))


def _writable(path: Path) -> bool:
    """Whether ``path`` is (or can be made) a folder this process can write into."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK | os.X_OK)


def numba_cache_dir() -> str:
    """The folder of numba's cache of shiplab's kernels.

    ``NUMBA_CACHE_DIR`` when set; else ``<cache_root()>/numba``; else, when that cannot be
    written (a read-only home), a folder of this user's in the system's temporary folder.
    """
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given:
        return given
    path = cache_root() / "numba"
    if not _writable(path):
        path = Path(tempfile.gettempdir()) / f"shiplab-numba-{getattr(os, 'getuid', lambda: 0)()}"
    return str(path)


def configure_numba() -> str:
    """Point numba's on-disk cache at :func:`numba_cache_dir` (before kernels are defined).

    Returns:
        The folder.
    """
    path = numba_cache_dir()
    os.environ.setdefault("NUMBA_CACHE_DIR", path)
    from numba.core import config

    config_any: Any = config
    config_any.CACHE_DIR = path  # read when a cache=True function is decorated
    return path
