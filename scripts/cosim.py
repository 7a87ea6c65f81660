#!/usr/bin/env python3
"""The vault as a system in a co-simulation engine: a thin wrapper of `polevault-cosim` (polevault_tools.cosim;
install the package with `source scripts/venv.sh`).

    python scripts/cosim.py                                  # systems/vault.ssd in libcosim: headline + PNG
    python scripts/cosim.py run --engine fmpy --step 1e-3 --png results/cosim_vault_fmpy.png
    python scripts/cosim.py run --system polevault           # PoleVault alone (built-in vaulter)
    python scripts/cosim.py build-ssp                        # -> $CARGO_TARGET_DIR/cosim/{vault,polevault}.ssp
"""

import sys

from polevault_tools.cosim import main

if __name__ == "__main__":
    sys.exit(main())
