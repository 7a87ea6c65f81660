#!/usr/bin/env bash
# The main job: builds PoleVault.fmu, runs the reference vault through it with fmpy, and the stiffness study
# (Fig. 8) on Dask, and Fig. 9 beam vs continuum (with VTK of the continuum vault in results/continuum/).
# Results and figures go to results/. Needs Rust (cargo) and python3 (scripts/venv.sh makes
# .venv with requirements.txt and the project's package python/, whose commands are polevault-*).
set -euo pipefail
cd "$(dirname "$0")"
source scripts/venv.sh
export MPLBACKEND=Agg
echo "==> cargo run --release -p fmu-pack"
cargo run --release -p fmu-pack
echo "==> cargo run --release -p fmu-pack --bin pack-vaulter"
cargo run --release -p fmu-pack --bin pack-vaulter
FMU="${CARGO_TARGET_DIR:-target}/fmu/PoleVault.fmu"
echo "==> polevault-reference $FMU"
polevault-reference "$FMU" --out results
echo "==> polevault-reference $FMU --scenario realTime (the vault in the timing of real vaults)"
polevault-reference "$FMU" --scenario realTime --out results/realtime
echo "==> polevault-fig8 $FMU"
polevault-fig8 "$FMU" --out results
echo "==> polevault-fig9 $FMU --vtk (beam vs continuum, VTK of the continuum vault)"
polevault-fig9 "$FMU" --out results --vtk
