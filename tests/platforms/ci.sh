#!/usr/bin/env bash
# Called from .ci/run: builds PoleVault.fmu and Vaulter.fmu for linux64 (glibc 2.17), win64 and darwin64
# with `fmu-pack --all-platforms` and `pack-vaulter --all-platforms`, then runs tests/python/test_platforms.py on
# them: fmu-pack's, binutils' and llvm-objdump's static checks of the binaries, the Windows binary under wine against the Linux one (tests/platforms/driver.c),
# fmpy validate and fmutool -check. A fresh machine has none of the tools: this script installs the Debian
# packages, the project's .venv and (through fmu-pack) the rustup targets, ziglang and cargo-zigbuild.
# The macOS binary (linked by rust-lld, which ships with the Rust toolchain) cannot run here; it is checked
# statically only, by fmu-pack and by llvm-objdump.
set -euo pipefail
cd "$(dirname "$0")/../.."
t0=$(date +%s)
TARGET="${CARGO_TARGET_DIR:-target}"
case "$TARGET" in /*) ;; *) TARGET="$PWD/$TARGET" ;; esac

loud() {
    echo
    echo "################################################################################"
    for line in "$@"; do echo "### $line"; done
    echo "################################################################################"
    echo
}

apt_needed=()
command -v x86_64-w64-mingw32-gcc >/dev/null || apt_needed+=(gcc-mingw-w64-x86-64)
command -v x86_64-w64-mingw32-objdump >/dev/null || apt_needed+=(binutils-mingw-w64-x86-64)
command -v wine >/dev/null || command -v wine64 >/dev/null || [ -x /usr/lib/wine/wine64 ] || apt_needed+=(wine64)
command -v readelf >/dev/null || apt_needed+=(binutils)
# llvm-objdump reads the macOS binary (fat header, Mach-O headers, export tries) independently of fmu-pack.
compgen -c llvm-objdump | grep -q . || apt_needed+=(llvm)
if [ "${#apt_needed[@]}" -gt 0 ]; then
    echo "==> apt-get install ${apt_needed[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -q --no-install-recommends "${apt_needed[@]}" >/dev/null
fi

# shellcheck disable=SC1091
source scripts/venv.sh

# The one piece that needs more than the package registries: rustup downloads the standard library of each
# target from the Rust distribution server. Without it the cross-platform part cannot run at all.
targets=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin)
if ! rustup target add "${targets[@]}"; then
    loud "SKIPPED: 'rustup target add ${targets[*]}' failed (no access to the Rust distribution server?)." \
         "The all-platform FMU was NOT built: the win64 / darwin64 / glibc-2.17 builds, the wine run and" \
         "tests/python/test_platforms.py did NOT run. Everything else in .ci/run did."
    exit 0
fi

echo "==> cargo run --release -p fmu-pack -- --all-platforms"
cargo run --release -p fmu-pack -- --all-platforms
echo "==> cargo run --release -p fmu-pack --bin pack-vaulter -- --all-platforms"
cargo run --release -p fmu-pack --bin pack-vaulter -- --all-platforms
t1=$(date +%s)

echo "==> pytest tests/python/test_platforms.py"
POLEVAULT_PLATFORMS_FMU="$TARGET/fmu/PoleVault.fmu" POLEVAULT_PLATFORMS_VAULTER_FMU="$TARGET/fmu/Vaulter.fmu" \
    POLEVAULT_WINEPREFIX="$TARGET/wineprefix" python -m pytest tests/python/test_platforms.py -v -rs
t2=$(date +%s)
echo "==> all platforms: build $((t1 - t0)) s (with installs), tests (wine included) $((t2 - t1)) s, total $((t2 - t0)) s"
