#!/usr/bin/env python3
"""`polevault-fig8` as a script: see polevault_tools.fig8 (needs the project's .venv: source scripts/venv.sh)."""

import sys

from polevault_tools.fig8 import main

if __name__ == "__main__":
    sys.exit(main())
