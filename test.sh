#!/usr/bin/env bash
# Every test: the Rust workspace (one cargo run: every crate compiled once), then the Python tests of the FMUs
# (fmpy, fmutool, libcosim, the scripts). Needs Rust (cargo) and python3.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/venv.sh
export MPLBACKEND=Agg
echo "==> cargo test --workspace --release"
cargo test --workspace --release
# The heaviest Python tests (marked heavy in tests/python/conftest.py: the Dask cluster, sweeps, searches) run
# in .ci/run.
echo "==> pytest tests/python -q -m 'not heavy'"
python -m pytest tests/python -q -m "not heavy"
