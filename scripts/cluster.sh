#!/usr/bin/env bash
# A local Dask cluster: a scheduler and N workers as separate processes on 127.0.0.1; prints the scheduler's
# address and the dashboard URL, and stops them cleanly on Ctrl-C or SIGTERM.
#   scripts/cluster.sh --workers 2 [--port 8786] [--dashboard-port 8787]
set -euo pipefail
source "$(dirname "$0")/venv.sh"
exec python -m polevault_tools.cluster "$@"
