"""Child process of test_lowlevel: restores a serialized FMU state into a new instance, runs N steps and writes
the outputs' bit pattern as JSON. Usage: continue_state.py FMU_DIR STATE_FILE N STEP T0 OUT_JSON"""

import json
import sys

from helpers import Slave, bits  # this script's folder is on sys.path as it is run as a script
from polevault_tools import fmu as pf


def main():
    fmu_dir, state_file, n, h, t0, out = sys.argv[1:7]
    model = pf.Model.read(fmu_dir)
    with Slave(fmu_dir, model, name="child") as s:
        with open(state_file, "rb") as f:
            blob = f.read()
        state = s.fmu.deSerializeFMUstate(blob)
        s.fmu.setFMUstate(state)
        s.fmu.freeFMUstate(state)
        s.time = float(t0)
        values = s.run(int(n), float(h))
    with open(out, "w") as f:
        json.dump({"bits": bits(values).hex()}, f)


if __name__ == "__main__":
    main()
