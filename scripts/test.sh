#!/usr/bin/env bash
# The whole test suite, from a fresh machine with only Python 3.11+:
# makes .venv (or $SHIPLAB_VENV), installs shiplab with its dev extra, then runs
# ruff (lint + format check), mypy over the typed package, pytest (tests + doctests) and the
# notebooks (nbmake, quick mode).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${SHIPLAB_VENV:-.venv}"
PY="${PYTHON:-python3}"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
"$VENV/bin/python" -m pip install -q -e ".[dev]"
echo "== ruff"
"$VENV/bin/ruff" check .
"$VENV/bin/ruff" format --check .
echo "== mypy"
"$VENV/bin/mypy"
echo "== pytest"
export SHIPLAB_QUICK=1 MPLBACKEND=Agg
"$VENV/bin/python" -m pytest -q -p no:cacheprovider "$@"
echo "== notebooks"
"$VENV/bin/python" -m pytest -q -p no:cacheprovider --nbmake --nbmake-timeout=600 notebooks/
