#!/usr/bin/env bash
# Install sudodem into ./.venv and run the demo simulation (writes out/deposition/).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/ensure_build_deps.sh
python3 -m venv .venv
.venv/bin/pip install -q --upgrade pip
.venv/bin/pip install -q .
.venv/bin/sudodem -x examples/deposition.py out/deposition
echo "results in out/deposition/ (energy.csv, packing.csv, summary.json)"
