#!/usr/bin/env bash
# Every test: the Rust workspace, then the Python tests of the FMU (fmpy, fmutool, the scripts).
# Needs Rust (cargo) and python3.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/venv.sh
export MPLBACKEND=Agg
# Two cargo runs: Vaulter.fmu's library (vaulter-fmu) links polevault without PoleVault's fmi2 exports, so it
# cannot be built in one run with the packages that need them (their features would unify).
echo "==> cargo test --release (polevault, fmu-pack, vaulter)"
cargo test --release
echo "==> cargo test --release -p vaulter-fmu"
cargo test --release -p vaulter-fmu
echo "==> pytest tests/python -q"
python -m pytest tests/python -q
