#!/usr/bin/env python3
"""The best pole for a vaulter, or the take-off speed for a pole: a thin wrapper of `polevault-best-pole`
(polevault_tools.best_pole; install the package with `source scripts/venv.sh`).

    python scripts/best_pole.py target/fmu/PoleVault.fmu --mass 80 --speed 8 --angle 18
    python scripts/best_pole.py target/fmu/PoleVault.fmu --speed-for 7.3 --set pole.E=35e9
"""

import sys

from polevault_tools.best_pole import main

if __name__ == "__main__":
    sys.exit(main())
