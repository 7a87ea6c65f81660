#!/usr/bin/env python3
"""`polevault-reference` as a script: see polevault_tools.reference (needs the project's .venv: source scripts/venv.sh)."""

import sys

from polevault_tools.reference import main

if __name__ == "__main__":
    sys.exit(main())
