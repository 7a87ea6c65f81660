# Sourced by run.sh, test.sh and scripts/cluster.sh: creates the project's virtualenv if missing, installs the pinned
# requirements.txt and the project's Python package (python/, editable) into it when either changed, and activates
# it. Needs only python3. POLEVAULT_VENV overrides the folder (default .venv at the top of the repository).
set -euo pipefail
_pv_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${POLEVAULT_VENV:-$_pv_root/.venv}"
PYTHON="${PYTHON:-python3}"
if [ ! -x "$VENV/bin/python" ]; then
    echo "==> creating the virtualenv $VENV"
    if ! "$PYTHON" -m venv "$VENV"; then
        echo "error: '$PYTHON -m venv' failed; on Debian/Ubuntu install python3-venv" >&2
        exit 1
    fi
fi
stamp="$VENV/.requirements.sha256"
want="$(cat "$_pv_root/requirements.txt" "$_pv_root/python/pyproject.toml" | sha256sum | cut -d' ' -f1):$_pv_root"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "$want" ]; then
    echo "==> pip install -r requirements.txt -e python"
    "$VENV/bin/python" -m pip install --disable-pip-version-check -q -r "$_pv_root/requirements.txt"
    "$VENV/bin/python" -m pip install --disable-pip-version-check -q --no-deps -e "$_pv_root/python"
    echo "$want" > "$stamp"
fi
unset _pv_root
# shellcheck disable=SC1091
source "$VENV/bin/activate"
