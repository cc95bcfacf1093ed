#!/usr/bin/env bash
# Install sudodem (with its test tools) into ./.venv and run every test: Rust unit/integration
# tests with the bindings compiled in (cargo, fasttest profile), clippy and rustdoc with warnings
# as errors, and the Python tests (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/ensure_build_deps.sh
python3 -m venv .venv
.venv/bin/pip install -q --upgrade pip
.venv/bin/pip install -q ".[test]"
cargo test --profile fasttest --features python
cargo clippy --profile fasttest --all-targets --features python -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --features python --profile fasttest
.venv/bin/python -m pytest tests/python -q
