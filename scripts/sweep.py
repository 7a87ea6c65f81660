#!/usr/bin/env python3
"""`polevault-sweep` as a script: see polevault_tools.sweep (needs the project's .venv: source scripts/venv.sh)."""

import sys

from polevault_tools.sweep import main

if __name__ == "__main__":
    sys.exit(main())
