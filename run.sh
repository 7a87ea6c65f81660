#!/usr/bin/env bash
# The main job: builds PoleVault.fmu, runs the reference vault through it with fmpy, and the stiffness study
# (Fig. 8) on Dask. Results and figures go to results/. Needs Rust (cargo) and python3.
set -euo pipefail
cd "$(dirname "$0")"
source scripts/venv.sh
export MPLBACKEND=Agg
echo "==> cargo run --release -p fmu-pack"
cargo run --release -p fmu-pack
FMU="${CARGO_TARGET_DIR:-target}/fmu/PoleVault.fmu"
echo "==> python scripts/run_reference.py $FMU"
python scripts/run_reference.py "$FMU" --out results
echo "==> python scripts/fig8.py $FMU"
python scripts/fig8.py "$FMU" --out results
