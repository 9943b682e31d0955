#!/usr/bin/env bash
# Peer comparison driver: makes bench/peer/.venv, installs requirements.txt into it, then
# runs run.py (builds ours in release, runs every workload once, prints the table).
# Arguments are passed on to run.py (see `bash run.sh --help`). Not part of CI.
set -euo pipefail
cd "$(dirname "$0")"

PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
    "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
command -v gcc >/dev/null || { echo "run.sh: gcc is needed for the C RHS (apt-get install gcc)" >&2; exit 2; }
exec .venv/bin/python run.py "$@"
