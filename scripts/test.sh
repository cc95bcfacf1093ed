#!/usr/bin/env bash
# Install sudodem (with its test tools) into ./.venv and run every test: Rust unit/integration
# tests (cargo, release profile) and the Python tests (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/ensure_build_deps.sh
python3 -m venv .venv
.venv/bin/pip install -q --upgrade pip
.venv/bin/pip install -q ".[test]"
cargo test --profile fasttest
.venv/bin/python -m pytest tests/python -q
