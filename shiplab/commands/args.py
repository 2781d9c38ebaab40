"""Argument types of the command line: every number checked where it is parsed.

A bad number (NaN, infinite, negative where a count is meant, outside its range) or port is
refused by argparse with one line naming the option and what was expected, and exit status 2,
before any work (:class:`Parser`).

Examples:
    >>> finite(lo=0.0, lo_open=True)("12.5"), count()("3"), port("8080")
    (12.5, 3, 8080)
    >>> finite(-90.0, 90.0)("nan")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number in [-90, 90], got 'nan'
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import NoReturn

__all__ = ["Parser", "count", "finite", "port", "seed"]


class Parser(argparse.ArgumentParser):
    """argparse's parser, with its errors on one line (``shiplab <command>: error: ...``)."""

    def error(self, message: str) -> NoReturn:
        """Print ``message`` on one line and exit with status 2 (argparse's usage error)."""
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(2)


def _range_text(lo: float | None, hi: float | None, lo_open: bool) -> str:
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f" {'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f" <= {hi:g}"
    return f" in {'(' if lo_open else '['}{lo:g}, {hi:g}]"


def finite(
    lo: float | None = None, hi: float | None = None, *, lo_open: bool = False
) -> Callable[[str], float]:
    """A finite float in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``); either bound optional."""
    expected = "expected a finite number" + _range_text(lo, hi, lo_open)

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{expected}, got {text!r}") from None
        below = lo is not None and (value <= lo if lo_open else value < lo)
        if not math.isfinite(value) or below or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"{expected}, got {text!r}")
        return value

    parse.__name__ = "finite"  # argparse names the type in its messages
    return parse


def count(least: int = 1, most: int | None = None) -> Callable[[str], int]:
    """A whole number ``>= least`` (and ``<= most``)."""
    expected = f"expected a whole number >= {least}" + (f" and <= {most}" if most else "")

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{expected}, got {text!r}") from None
        if value < least or (most is not None and value > most):
            raise argparse.ArgumentTypeError(f"{expected}, got {text!r}")
        return value

    parse.__name__ = "count"
    return parse


#: A TCP port (1-65535).
port = count(1, 65535)

#: A random seed (numpy's: a whole number >= 0).
seed = count(0)
