"""The vault as a system: systems/*.ssd zipped with the built FMUs into .ssp files and run in
libcosim (libcosimpy) and in fmpy's simulate_ssp.

- PoleVault alone (systems/polevault.ssd, built-in vaulter): both engines give the reference vault's h_max within
  1e-9 m of fmpy.simulate_fmu at the same communication step.
- The coupled vault (systems/vault.ssd, PoleVault driven by Vaulter.fmu, which conftest builds): both engines
  reproduce the built-in vault's h_max within 1 cm at a 1 ms step, and the trend over the 16-point stiffness sweep.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from polevault_tools import cosim
from polevault_tools import fmu as pf

ROOT = pathlib.Path(__file__).resolve().parents[2]
STEP = 1e-3


@pytest.fixture(scope="session")
def polevault_ssp(fmu_path, tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("ssp") / "polevault.ssp"
    return cosim.build_ssp(ROOT / "systems" / "polevault.ssd", out, {"PoleVault.fmu": fmu_path})


@pytest.fixture(scope="session")
def vault_ssp(fmu_path, vaulter_fmu, tmp_path_factory) -> pathlib.Path:
    """The coupled system with both FMUs (Vaulter.fmu built by conftest's fixture, never skipped)."""
    vaulter = pathlib.Path(vaulter_fmu)
    out = tmp_path_factory.mktemp("ssp") / "vault.ssp"
    return cosim.build_ssp(ROOT / "systems" / "vault.ssd", out, {"PoleVault.fmu": fmu_path, "Vaulter.fmu": vaulter})


@pytest.fixture(scope="session")
def vault_ssps(vault_ssp, fmu_path, vaulter_fmu, tmp_path_factory) -> dict[str, pathlib.Path]:
    """The coupled system per engine. libcosim ignores FMI 2 Enumeration variables, so while PoleVault declares
    vaulter.motionSource as one, libcosim gets the same SSD with the FMUs' Enumerations declared as Integers
    (`build_ssp(enums_as_integers=True)`: modelDescription.xml only, binaries unchanged) -- without it libcosim would
    drop the binding and run the built-in vaulter (test_libcosim_refuses_an_enumeration_binding)."""
    md = pf.Model.read(pf.extract(fmu_path))
    ssps = {"fmpy": vault_ssp, "libcosim": vault_ssp}
    if md.variable("vaulter.motionSource").type == "Enumeration":
        out = tmp_path_factory.mktemp("ssp") / "vault_int.ssp"
        ssps["libcosim"] = cosim.build_ssp(ROOT / "systems" / "vault.ssd", out,
                                           {"PoleVault.fmu": fmu_path, "Vaulter.fmu": vaulter_fmu},
                                           enums_as_integers=True)
    return ssps


@pytest.fixture(scope="session")
def builtin_at_step(fmu_dir, model):
    """fmpy.simulate_fmu of the default experiment at a given communication step (memoised)."""
    cache = {}

    def get(step: float, **start_values):
        key = (step, tuple(sorted(start_values.items())))
        if key not in cache:
            cache[key] = pf.simulate(fmu_dir, model=model, start_values=start_values, output_interval=step,
                                     output=["vault.hMax", "vault.xAtHMax", "vault.valid", "vault.releaseTime"])
        return cache[key]

    return get


# --- the SSP files ------------------------------------------------------------------------------------------------
def test_ssds_are_ssp_1_0(fmu_path):
    """Both SSDs validate against the SSP 1.0 schema (fmpy's copy) and name the step libcosim reads."""
    from fmpy.ssp.ssd import validate_tree
    from lxml import etree

    for name in ("polevault", "vault"):
        path = ROOT / "systems" / f"{name}.ssd"
        validate_tree(etree.parse(str(path)).getroot(), "SystemStructureDescription.xsd")
        sd = cosim.SystemDescription.read(path)
        assert sd.step_size == STEP and sd.stop_time == 2.5


def test_polevault_ssp_contents(polevault_ssp, fmu_path):
    with zipfile.ZipFile(polevault_ssp) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/PoleVault.fmu"]
        assert z.read("resources/PoleVault.fmu") == pathlib.Path(fmu_path).read_bytes()
        assert z.read("SystemStructure.ssd") == (ROOT / "systems" / "polevault.ssd").read_bytes()


def test_vault_ssd_against_polevault(fmu_path):
    """The PoleVault side of the coupled SSD matches PoleVault.fmu's model description (the Vaulter side is checked
    by build_ssp when Vaulter.fmu exists)."""
    sd = cosim.SystemDescription.read(ROOT / "systems" / "vault.ssd")
    sd.components = [c for c in sd.components if c.name == "PoleVault"]
    sd.connections = []
    assert cosim.check_against_fmus(sd, {"PoleVault.fmu": pathlib.Path(fmu_path)}) == []
    pv = cosim.SystemDescription.read(ROOT / "systems" / "vault.ssd").component("PoleVault")
    assert ("vaulter.motionSource", "Integer", "2") in pv.parameters


def test_build_ssp_names_a_missing_fmu(tmp_path, fmu_path):
    with pytest.raises(FileNotFoundError, match="Vaulter.fmu"):
        cosim.build_ssp(ROOT / "systems" / "vault.ssd", tmp_path / "v.ssp",
                        {"PoleVault.fmu": fmu_path, "Vaulter.fmu": str(tmp_path / "Vaulter.fmu")})


def test_enumerations_as_integers(tmp_path, fmu_path, builtin_at_step):
    """The libcosim workaround: only the declarations change, and libcosim can then set vaulter.motionSource (external
    with unconnected inputs holds the take-off posture: a different vault)."""
    out = tmp_path / "PoleVault.fmu"
    assert cosim.enumerations_as_integers(fmu_path, out) == [
        "pole.initialVelocity", "vaulter.motionSource", "control.interpolation", "pole.stiffnessFrom", "pole.model",
        "vaulter.reference", "pole.profile"]
    with zipfile.ZipFile(fmu_path) as a, zipfile.ZipFile(out) as b:
        assert a.namelist() == b.namelist()
        for n in a.namelist():
            if n != "modelDescription.xml":
                assert a.read(n) == b.read(n)
    ssp = cosim.build_ssp(ROOT / "systems" / "polevault.ssd", tmp_path / "p.ssp", {"PoleVault.fmu": fmu_path},
                          enums_as_integers=True)
    ref = cosim.run_libcosim(ssp, stop_time=0.5, params={"PoleVault.vaulter.motionSource": 1})
    ext = cosim.run_libcosim(ssp, stop_time=0.5, params={"PoleVault.vaulter.motionSource": 2})
    np.testing.assert_allclose(ext.values["PoleVault.vaulter.xRel"], -1.04111127707066, rtol=0, atol=1e-9)
    assert ref.values["PoleVault.vaulter.xRel"][-1] != ext.values["PoleVault.vaulter.xRel"][-1]


def test_build_ssp_refuses_a_wrong_connector(tmp_path, fmu_path):
    bad = tmp_path / "bad.ssd"
    text = (ROOT / "systems" / "polevault.ssd").read_text()
    text = text.replace('name="mass.x" kind="output"', 'name="mass.xx" kind="output"')
    text = text.replace('name="vault.valid" kind="output"><ssc:Boolean/>', 'name="vault.valid" kind="output"><ssc:Real/>')
    bad.write_text(text)
    with pytest.raises(ValueError) as e:
        cosim.build_ssp(bad, tmp_path / "bad.ssp", {"PoleVault.fmu": fmu_path})
    assert "PoleVault.mass.xx: no such variable" in str(e.value)
    assert "PoleVault.vault.valid: connector type Real, variable type Boolean" in str(e.value)


# --- PoleVault alone in both engines ---------------------------------------------------------------------------
@pytest.mark.parametrize("engine", ["libcosim", "fmpy"])
def test_polevault_alone_matches_simulate_fmu(engine, polevault_ssp, builtin_at_step):
    """The one-FMU system gives the built-in reference vault: h_max, x at h_max, release time within 1e-9 of
    fmpy.simulate_fmu at the same 1 ms communication step."""
    res = cosim.run(polevault_ssp, engine)
    assert res.step_size == STEP and len(res.time) == 2500 and res.time[-1] == pytest.approx(2.5)
    ref = builtin_at_step(STEP)
    hl = res.headline()
    print(f"{engine}: {hl} ({res.wall_time:.2f} s)")
    assert abs(hl["h_max"] - ref.final("vault.hMax")) < 1e-9
    assert abs(hl["x_at_h_max"] - ref.final("vault.xAtHMax")) < 1e-9
    assert abs(hl["release_time"] - ref.final("vault.releaseTime")) < 1e-9
    assert hl["valid"] == ref.final("vault.valid")
    assert 7.6 < hl["h_max"] < 7.7  # docs/results.md: 7.658 m


def test_engines_agree_sample_by_sample(polevault_ssp):
    """libcosim and fmpy record the same trajectory at the same communication points (time columns aligned)."""
    a = cosim.run_libcosim(polevault_ssp, stop_time=1.0)
    b = cosim.run_fmpy(polevault_ssp, stop_time=1.0)
    np.testing.assert_allclose(a.time, b.time, rtol=0, atol=1e-12)
    for k in ("PoleVault.mass.x", "PoleVault.mass.y", "PoleVault.tip.x", "PoleVault.pole.shape.y[6]"):
        np.testing.assert_allclose(a.values[k], b.values[k], rtol=0, atol=1e-9)
    assert (a.values["PoleVault.vault.released"] == b.values["PoleVault.vault.released"]).all()
    assert (a.values["PoleVault.vault.phase"] == b.values["PoleVault.vault.phase"]).all()


def test_libcosim_parameter_override(polevault_ssp, builtin_at_step):
    """A parameter set on top of the SSD (here pole.E) reaches the FMU in libcosim as in fmpy."""
    a = cosim.run_libcosim(polevault_ssp, params={"PoleVault.pole.E": 36e9})
    b = cosim.run_fmpy(polevault_ssp, params={"PoleVault.pole.E": 36e9})
    ref = builtin_at_step(STEP, **{"pole.E": 36e9})
    assert abs(a.final("PoleVault.vault.hMax") - ref.final("vault.hMax")) < 1e-9
    assert abs(b.final("PoleVault.vault.hMax") - ref.final("vault.hMax")) < 1e-9
    assert ref.final("vault.valid") is True  # docs/results.md: 36 GPa is the best valid trial, 7.45 m


def test_libcosim_refuses_an_enumeration_binding(tmp_path, fmu_path):
    """libcosim ignores FMI 2 Enumeration variables, so a binding of vaulter.motionSource would be dropped with only a
    warning; run_libcosim refuses to run such a system instead of running it in the reference mode."""
    md = pf.Model.read(pf.extract(fmu_path))
    if md.variable("vaulter.motionSource").type != "Enumeration":
        pytest.skip("vaulter.motionSource is no longer an Enumeration")
    ssd = tmp_path / "ext.ssd"
    text = (ROOT / "systems" / "polevault.ssd").read_text()
    binding = ('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
               '<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>'
               '<ssv:Parameter name="vaulter.motionSource"><ssv:Integer value="2"/></ssv:Parameter>'
               '</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>'
               '</ssd:ParameterBindings>\n      </ssd:Component>')
    ssd.write_text(text.replace("</ssd:Component>", binding, 1))
    ssp = cosim.build_ssp(ssd, tmp_path / "ext.ssp", {"PoleVault.fmu": fmu_path})
    with pytest.raises(cosim.CosimError, match="PoleVault.vaulter.motionSource = 2"):
        cosim.run_libcosim(ssp, stop_time=0.01)


def test_plain_simulate_ssp_starts_inputs_at_zero(tmp_path, fmu_path):
    """Why run_fmpy seeds the connectors: fmpy's simulate_ssp starts every connector at 0.0, so the first doStep of
    PoleVault in external mode gets the relative position (0, 0) instead of the posture it was initialised with, and
    the FMU discards the 1.086 m jump (here the inputs come from system connectors held at the take-off posture)."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    text = (ROOT / "systems" / "polevault.ssd").read_text()
    text = text.replace('description="PoleVault.fmu with its built-in vaulter">', 'description="x">\n'
                        '<ssd:Connectors><ssd:Connector name="xRel" kind="input"><ssc:Real/></ssd:Connector>'
                        '<ssd:Connector name="yRel" kind="input"><ssc:Real/></ssd:Connector></ssd:Connectors>')
    text = text.replace('<ssd:Connectors>\n          <ssd:Connector name="mass.x"',
                        '<ssd:Connectors>\n<ssd:Connector name="input.xRel" kind="input"><ssc:Real/></ssd:Connector>'
                        '<ssd:Connector name="input.yRel" kind="input"><ssc:Real/></ssd:Connector>\n'
                        '          <ssd:Connector name="mass.x"')
    text = text.replace('</ssd:Elements>', '</ssd:Elements><ssd:Connections>'
                        '<ssd:Connection startConnector="xRel" endElement="PoleVault" endConnector="input.xRel"/>'
                        '<ssd:Connection startConnector="yRel" endElement="PoleVault" endConnector="input.yRel"/>'
                        '</ssd:Connections>')
    ssp = tmp_path / "ext.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", text)
        z.write(fmu_path, "resources/PoleVault.fmu")
    ps = ParameterSet(name="p", parameters=[Parameter(name="PoleVault.vaulter.motionSource", value="2")])
    log = cosim.fmpy_log()  # fmpy's default logger may point to a freed callback: see cosim._FmpyLog
    posture = {"xRel": lambda t: -1.04111127707066, "yRel": lambda t: 0.30961981216240925}
    with pytest.raises(Exception, match="discard"):
        simulate_ssp(str(ssp), stop_time=0.01, step_size=1e-3, parameter_set=ps, input=posture)
    assert any("the enforced relative motion would reach" in t and "faster than 25 m/s" in t
               for t in log.problems()), log.problems()


def reconstructed_tip_frame_angle(res, pv: str = "PoleVault") -> np.ndarray:
    """ψ as the tools reconstructed it before PoleVault.fmu had the output tip.angle: the FMU holds the mass at
    p_m = p_tip + R(ψ) r with r = (vaulter.xRel, vaulter.yRel), so ψ = atan2(p_m − p_tip) − atan2(r) where |r| ≥ 0.2 m;
    elsewhere the angle of the pole's last chord (stations 10–11), shifted by the difference between the two
    interpolated from the neighbouring samples."""
    v = res.values
    dx = v[f"{pv}.mass.x"] - v[f"{pv}.tip.x"]
    dy = v[f"{pv}.mass.y"] - v[f"{pv}.tip.y"]
    rx, ry = v[f"{pv}.vaulter.xRel"], v[f"{pv}.vaulter.yRel"]
    chord = np.arctan2(v[f"{pv}.pole.shape.y[11]"] - v[f"{pv}.pole.shape.y[10]"],
                       v[f"{pv}.pole.shape.x[11]"] - v[f"{pv}.pole.shape.x[10]"])
    exact = np.arctan2(dy, dx) - np.arctan2(ry, rx)
    ok = np.hypot(rx, ry) >= 0.2
    corr = np.angle(np.exp(1j * (exact - chord)))
    if ok.any():
        idx = np.arange(len(chord))
        corr = np.interp(idx, idx[ok], corr[ok])
    return chord + corr


def angle_diff(a, b) -> np.ndarray:
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))


# Measured 2026-12-24 (plain and coupled, libcosim and fmpy, 1 ms, 0-2.5 s): tip.angle equals the reconstruction
# within 8.9e-16 rad at every sample, before and after the release (|r| < 0.2 m never occurs in these runs).
PSI_TOL = 1e-12


def test_tip_frame_angle_is_the_fmus_output_and_the_connector_frame(polevault_ssp):
    """ψ is PoleVault.fmu's tip.angle (recorded although the SSD has no connector for it): it equals the
    reconstruction from the connector (p_m − p_tip = R(ψ) r), agrees with the pole's last chord to within the
    chord's curvature error, and starts at π − φ0 (the straight pole at 30°); the valid band comes from the FMU."""
    res = cosim.run_libcosim(polevault_ssp)
    assert "tip.angle" not in [k.name for k in cosim.SystemDescription.read(polevault_ssp).component("PoleVault").connectors]
    psi = cosim.tip_frame_angle(res)
    assert np.array_equal(psi, res.values["PoleVault.tip.angle"])
    d = angle_diff(psi, reconstructed_tip_frame_angle(res))
    print(f"plain: max |tip.angle - reconstruction| {d.max():.3g} rad")
    assert d.max() < PSI_TOL
    v = res.values
    chord = np.arctan2(v["PoleVault.pole.shape.y[11]"] - v["PoleVault.pole.shape.y[10]"],
                       v["PoleVault.pole.shape.x[11]"] - v["PoleVault.pole.shape.x[10]"])
    on = ~v["PoleVault.vault.released"]
    assert abs(psi[0] - (np.pi - np.radians(30))) < 0.05
    assert np.max(angle_diff(psi, chord)[on & (res.time <= 0.7)]) < np.radians(15)
    assert cosim.valid_band(res) == (0.0, 0.8)


def test_an_fmu_without_tip_angle_is_a_clear_error():
    res = cosim.Result("libcosim", "old", 1e-3, np.array([1e-3]), {"PoleVault.tip.x": np.zeros(1)}, 0.0)
    with pytest.raises(cosim.CosimError, match=r"no PoleVault.tip.angle.*no variable tip.angle.*rebuild"):
        cosim.tip_frame_angle(res)
    with pytest.raises(cosim.CosimError, match=r"no PoleVault.vault.validXMin"):
        cosim.valid_band(res)


def test_script_draws_the_one_fmu_system(tmp_path, fmu_path):
    env = dict(os.environ, POLEVAULT_FMU=str(fmu_path))
    png = tmp_path / "pv.png"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "cosim.py"), "run", "--system", "polevault",
                        "--png", str(png), "--stop", "1.5"],
                       cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "h_max 7.65" in r.stdout and png.stat().st_size > 10_000


# --- the coupled vault ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("engine", ["libcosim", "fmpy"])
def test_coupled_vault_reproduces_builtin(engine, vault_ssps, builtin_at_step):
    """PoleVault driven by Vaulter.fmu at a 1 ms communication step: h_max within 1 cm of the built-in vault."""
    res = cosim.run(vault_ssps[engine], engine)
    ref = builtin_at_step(STEP)
    hl = res.headline()
    print(f"{engine}: coupled {hl}, built-in h_max {ref.final('vault.hMax'):.4f} ({res.wall_time:.2f} s)")
    # Measured 2026-12-15: +2.9 mm at 1 ms in both engines (before the prediction from the last samples: +12.9 mm with
    # the one-step lag, +15.3 mm with a fixed 10 ms transition).
    assert abs(hl["h_max"] - ref.final("vault.hMax")) < 0.01, (
        f"coupled h_max {hl['h_max']:.4f} m, built-in {ref.final('vault.hMax'):.4f} m at the same 1 ms step")
    assert abs(hl["release_time"] - ref.final("vault.releaseTime")) < 0.01
    assert res.values["PoleVault.vault.released"][-1]


SWEEP_E = np.linspace(30e9, 45e9, 16)


def valid_set_close(a: set[int], b: set[int]) -> bool:
    """Every valid grid point of one sweep is within one grid point of a valid point of the other."""
    return all(any(abs(i - j) <= 1 for j in b) for i in a) and all(any(abs(i - j) <= 1 for j in a) for i in b)


@pytest.fixture(scope="session")
def builtin_sweep(builtin_at_step):
    runs = [builtin_at_step(STEP, **{"pole.E": float(E)}) for E in SWEEP_E]
    return (np.array([r.final("vault.hMax") for r in runs]),
            {i for i, r in enumerate(runs) if r.final("vault.valid")})


@pytest.mark.parametrize("engine", ["libcosim", "fmpy"])
def test_coupled_stiffness_sweep_trend(engine, vault_ssps, builtin_sweep):
    """The 16-point sweep E = 30...45 GPa through the coupled system: h_max changes with E in the same direction as
    the built-in vault's between every pair of neighbours, and the valid trials are the same ±1 grid point."""
    h_ref, valid_ref = builtin_sweep
    h, valid, failed = [], set(), []
    for i, E in enumerate(SWEEP_E):
        try:
            res = cosim.run(vault_ssps[engine], engine, params={"PoleVault.pole.E": float(E)})
        except cosim.CosimError as e:
            failed.append(f"E = {E / 1e9:g} GPa: {e}")
            h.append(np.nan)
            continue
        h.append(res.final("PoleVault.vault.hMax"))
        if res.final("PoleVault.vault.valid"):
            valid.add(i)
    h = np.array(h)
    # The built-in vault itself moves the mass at up to 20.04 m/s (45 GPa) relative to the hands before the release:
    # the FMU's limit on the enforced speed (25 m/s) leaves room for it.
    assert not failed, f"{len(failed)} of 16 coupled runs failed:\n" + "\n".join(failed)
    print(f"{engine}: h_max {np.round(h, 4).tolist()}, valid {sorted(valid)}; built-in "
          f"{np.round(h_ref, 4).tolist()}, valid {sorted(valid_ref)}; max |diff| {np.max(np.abs(h - h_ref)):.4f} m")
    assert (np.sign(np.diff(h)) == np.sign(np.diff(h_ref))).all()
    assert valid_ref and valid_set_close(valid, valid_ref)


def test_coupled_drawing_frame(vault_ssps, tmp_path):
    """The drawing's transform: ψ (tip.angle) equals the reconstruction from the connector on the coupled run too;
    the Vaulter's prescribed mass centre, taken from the tip frame to the world with tip.x/y and ψ, is where PoleVault holds the mass (while connected; apart by the one step the prescription is behind), and
    the drawn body's Table 1 mass centre is near it; the script draws the coupled vault."""
    res = cosim.run_libcosim(vault_ssps["libcosim"])
    v = res.values
    on = ~v["PoleVault.vault.released"]
    dpsi = angle_diff(cosim.tip_frame_angle(res), reconstructed_tip_frame_angle(res))
    print(f"coupled: max |tip.angle - reconstruction| {dpsi.max():.3g} rad")
    assert dpsi.max() < PSI_TOL
    wx, wy = cosim.to_world(res, v["Vaulter.vaulter.xRel"], v["Vaulter.vaulter.yRel"])
    d = np.hypot(wx - v["PoleVault.mass.x"], wy - v["PoleVault.mass.y"])[on]
    masses = np.array([3.52, 4.48, 6.48, 39.8, 16.0, 9.76])  # Table 1, src/vault/body.rs
    cx = sum(m * 0.5 * (v[f"Vaulter.body.x[{a}]"] + v[f"Vaulter.body.x[{b}]"])
             for m, (a, b) in zip(masses, cosim.BODY_SEGMENTS)) / masses.sum()
    cy = sum(m * 0.5 * (v[f"Vaulter.body.y[{a}]"] + v[f"Vaulter.body.y[{b}]"])
             for m, (a, b) in zip(masses, cosim.BODY_SEGMENTS)) / masses.sum()
    bx, by = cosim.to_world(res, cx, cy)
    db = np.hypot(bx - v["PoleVault.mass.x"], by - v["PoleVault.mass.y"])[on]
    print(f"prescribed COM vs mass: max {d.max() * 1e3:.1f} mm; drawn body COM vs mass: median {np.median(db) * 1e3:.1f}"
          f" mm, max {db.max() * 1e3:.1f} mm")
    assert d.max() < 0.02
    assert np.median(db) < 0.01 and db.max() < 0.10  # Vaulter: the drawn posture's COM is within cm of x_rel, y_rel
    png = tmp_path / "vault.png"
    cosim.draw(res, png)
    assert png.stat().st_size > 30_000


def test_script_draws_the_coupled_vault(vault_ssp, tmp_path, fmu_path, vaulter_fmu):
    """`python scripts/cosim.py` (the newcomer's command): the coupled vault in libcosim, headline and PNG."""
    env = dict(os.environ, POLEVAULT_FMU=str(fmu_path), VAULTER_FMU=str(vaulter_fmu),
               CARGO_TARGET_DIR=str(tmp_path / "target"))
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "cosim.py")], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "vault in libcosim, step 0.001 s, 2500 steps" in r.stdout and "h_max 7.6" in r.stdout
    assert (tmp_path / "results" / "cosim_vault.png").stat().st_size > 30_000


def test_console_script_is_installed():
    import shutil

    assert shutil.which("polevault-cosim"), "pip install -e python (scripts/venv.sh) installs polevault-cosim"
