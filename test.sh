#!/usr/bin/env bash
# Every test: the Rust workspace, then the Python tests of the FMU (fmpy, fmutool, the scripts).
# Needs Rust (cargo) and python3.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/venv.sh
export MPLBACKEND=Agg
echo "==> cargo test --release --workspace"
cargo test --release --workspace
echo "==> pytest tests/python -q"
python -m pytest tests/python -q
