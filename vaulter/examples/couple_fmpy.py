"""PoleVault.fmu (vaulter.motionSource = external) driven by Vaulter.fmu, coupled by name, against the built-in
vaulter: a plain fmpy master (Jacobi: both FMUs step from the outputs at the same communication point). A smoke
test of the coupling by a plain master (the SSP system is systems/vault.ssd).

    python vaulter/examples/couple_fmpy.py target/fmu/PoleVault.fmu target/fmu/Vaulter.fmu [step=1e-3]

Measured (docs/coupling.md): coupled h_max 7.6581 m against the built-in 7.6584 m at 1 ms (-0.3 mm); 0.5 ms
-0.4 mm, 2 ms -1.8 mm; 5 ms +5.8 cm (the release falls on the communication point 0.715 s instead of 0.7132 s).
"""
import sys
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
T = 2.5
def load(path, name):
    md = read_model_description(path)
    d = extract(path)
    s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate(loggingOn=False)
    return md, s, {v.name: v.valueReference for v in md.modelVariables}

def couple(PV_FMU, VA_FMU, h=1e-3):
    """(built-in h_max, its release time, coupled h_max, the communication point Vaulter.release turned true)."""
    pmd, pv, P = load(PV_FMU, 'pv')
    vmd, va, V = load(VA_FMU, 'va')
    # reference run
    rmd, ref, R = load(PV_FMU, 'ref')
    ref.setupExperiment(startTime=0.0); ref.enterInitializationMode(); ref.exitInitializationMode()
    t = 0.0
    while t < T - 1e-9:
        ref.doStep(t, h); t += h
    href = ref.getReal([R['vault.hMax']])[0]; rel_t = ref.getReal([R['vault.releaseTime']])[0]
    L = 4.2
    pv.setInteger([P['vaulter.motionSource']], [2])
    for s_ in (pv, va):
        s_.setupExperiment(startTime=0.0); s_.enterInitializationMode()
    # initial: PV starts from input position; take Vaulter's initial output (from PV's initial phi, hrel)
    phi0, hrel0 = pv.getReal([P['pole.chordAngle'], P['vaulter.hRel']])
    va.setReal([V['pole.chordAngle'], V['vaulter.hRel']], [phi0, hrel0])
    x0, y0 = va.getReal([V['vaulter.xRel'], V['vaulter.yRel']])
    pv.setReal([P['input.xRel'], P['input.yRel']], [x0, y0])
    pv.exitInitializationMode(); va.exitInitializationMode()
    t = 0.0; released_at = None
    while t < T - 1e-9:
        x, y, vx, vy = va.getReal([V['vaulter.xRel'], V['vaulter.yRel'], V['vaulter.vxRel'], V['vaulter.vyRel']])
        rel = va.getBoolean([V['vaulter.release']])[0]
        if rel and released_at is None: released_at = t
        if released_at is None:
            pv.setReal([P['input.xRel'], P['input.yRel']], [x, y])
            pv.setRealInputDerivatives([P['input.xRel'], P['input.yRel']], [1, 1], [vx, vy])
        else:
            # After the release PoleVault.fmu still checks the position inputs: hold them.
            pv.setRealInputDerivatives([P['input.xRel'], P['input.yRel']], [1, 1], [0.0, 0.0])
        pv.setBoolean([P['input.release']], [bool(rel)])
        phi, hrel, mvy = pv.getReal([P['pole.chordAngle'], P['vaulter.hRel'], P['mass.vy']])
        va.setReal([V['pole.chordAngle'], V['vaulter.hRel']], [phi, hrel])
        va.setRealInputDerivatives([V['vaulter.hRel']], [1], [mvy / L])
        pv.doStep(t, h)
        va.doStep(t, h)
        t += h
    hmax = pv.getReal([P['vault.hMax']])[0]
    return href, rel_t, hmax, released_at


if __name__ == "__main__":
    PV_FMU, VA_FMU = sys.argv[1], sys.argv[2]
    h = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-3
    href, rel_t, hmax, released_at = couple(PV_FMU, VA_FMU, h)
    print(f"h = {h*1e3:g} ms: built-in h_max = {href:.4f} m (release {rel_t:.4f} s); coupled PoleVault+Vaulter h_max = {hmax:.4f} m (release {released_at}), diff {100*(hmax-href):.2f} cm")
