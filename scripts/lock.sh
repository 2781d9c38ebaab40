#!/usr/bin/env bash
# Refresh requirements/lock.txt, the exact versions that scripts/test.sh (and CI) installs:
# every extra of pyproject.toml, the dev tools, and the installers (requirements/installers.in),
# resolved for CPython 3.11 on x86-64 Linux, with torch at the CPU build's version 2.13.0.
# The package's own requirements stay ranges (pyproject.toml); only this file pins.
#   bash scripts/lock.sh            # then commit requirements/lock.txt with the change that needed it
#   bash scripts/lock.sh --upgrade  # every pin to its newest release (else the current pins stay,
#                                   # and only what pyproject.toml newly needs is resolved)
#   bash scripts/test.sh --latest   # the suite on the newest releases instead (not part of CI)
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${SHIPLAB_VENV:-.venv}"
UV="$VENV/bin/uv"
[ -x "$UV" ] || { "${PYTHON:-python3}" -m pip install -q --user uv >/dev/null 2>&1 && UV="$(python3 -m site --user-base)/bin/uv"; } || UV=uv
echo "torch==2.13.0" > requirements/.torch.txt
trap 'rm -f requirements/.torch.txt' EXIT
FIND_LINKS=()
[ -d /opt/wheels ] && FIND_LINKS=(--find-links /opt/wheels)  # where a CPU build of torch lies, if anywhere
UPGRADE=()
if [ "${1:-}" = "--upgrade" ]; then
  UPGRADE=(--upgrade)
else  # uv prefers the versions already in its output file
  grep -v '^#' requirements/lock.txt | sed -e 's/^torch==2\.13\.0$/torch==2.13.0+cpu/' > requirements/lock.txt.new
fi
"$UV" pip compile "${UPGRADE[@]}" pyproject.toml requirements/installers.in --all-extras \
  --python-version 3.11 --python-platform x86_64-manylinux_2_28 \
  -c requirements/.torch.txt "${FIND_LINKS[@]}" --no-header --quiet -o requirements/lock.txt.new
# the CPU and CUDA wheels share the version 2.13.0: pin the version, let pip's index pick the build
sed -e 's/^torch==2\.13\.0+cpu$/torch==2.13.0/' requirements/lock.txt.new > requirements/lock.txt.body
{
  echo "# The exact versions scripts/test.sh installs (pip -c): every extra, the dev tools, the installers."
  echo "# Made by: bash scripts/lock.sh (uv pip compile over pyproject.toml and requirements/installers.in)."
  cat requirements/lock.txt.body
} > requirements/lock.txt
rm -f requirements/lock.txt.new requirements/lock.txt.body
echo "requirements/lock.txt: $(grep -c '^[a-zA-Z]' requirements/lock.txt) packages pinned"
