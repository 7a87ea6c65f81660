"""The FMI 2.0 Co-Simulation interface through fmpy's low-level FMU2Slave: states, serialization, reset, threads,
the state machine, bad arguments, a failing step, input derivatives and logging."""

from __future__ import annotations

import ctypes
import json
import math
import os
import subprocess
import sys
import threading

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import fmi2CoSimulation, fmi2ModelExchange

from helpers import FMICallException, Slave, bits, fmi2Discard, fmi2Error, fmi2OK
from polevault_tools import fmu as pf

HERE = os.path.dirname(os.path.abspath(__file__))


def test_version_and_types_platform(slaves):
    s = slaves()
    assert s.fmu.getVersion() == "2.0"
    assert s.fmu.getTypesPlatform() == "default"


# --- FMU state ---------------------------------------------------------------------------------------------------


def test_get_and_set_fmu_state_round_trip(slaves, step_size):
    s = slaves().init()
    s.run(20, step_size)
    state = s.fmu.getFMUstate()
    t_saved = s.time
    first = s.run(30, step_size)
    s.fmu.setFMUstate(state)
    s.time = t_saved
    assert s.last_successful_time() == pytest.approx(t_saved, abs=1e-12)
    second = s.run(30, step_size)
    assert bits(first) == bits(second)
    # the same state can be restored twice, and updated in place
    s.fmu.setFMUstate(state)
    s.time = t_saved
    assert bits(s.run(30, step_size)) == bits(first)
    s.fmu.fmi2GetFMUstate(s.fmu.component, ctypes.byref(state))
    s.fmu.freeFMUstate(state)


def test_state_saved_before_a_parameter_change_restores_it(slaves, model, step_size):
    """A state saved in the instantiated phase keeps its parameter values."""
    e = "pole.E"
    s = slaves()
    state = s.fmu.getFMUstate()
    e0 = float(model.variable(e).start)
    s.set(e, 0.8 * e0)
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    s.init()
    assert s.get(e) == e0


def _serialize(s: Slave) -> bytes:
    state = s.fmu.getFMUstate()
    data = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    return bytes(data)


def test_serialize_deserialize_into_the_same_instance(slaves, step_size):
    s = slaves().init()
    s.run(25, step_size)
    t_saved = s.time
    blob = _serialize(s)
    first = s.run(25, step_size)
    state = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(state)
    s.fmu.freeFMUstate(state)
    s.time = t_saved
    assert bits(s.run(25, step_size)) == bits(first)


def test_serialized_state_continues_bit_identically_in_a_new_instance(slaves, step_size):
    s = slaves(name="original").init()
    s.run(25, step_size)
    t_saved = s.time
    blob = _serialize(s)
    first = s.run(25, step_size)

    fresh = slaves(name="fresh")  # only instantiated: the state brings parameters, time and mode
    state = fresh.fmu.deSerializeFMUstate(blob)
    fresh.fmu.setFMUstate(state)
    fresh.fmu.freeFMUstate(state)
    fresh.time = t_saved
    assert bits(fresh.run(25, step_size)) == bits(first)


def test_serialized_state_into_an_initialized_instance_with_other_parameters(slaves, model, step_size):
    e = "pole.E"
    s = slaves().init()
    s.run(10, step_size)
    t_saved = s.time
    blob = _serialize(s)
    first = s.run(10, step_size)
    other = slaves().init({e: 0.8 * float(model.variable(e).start)})
    other.run(3, step_size)
    state = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(state)
    other.fmu.freeFMUstate(state)
    other.time = t_saved
    assert other.get(e) == s.get(e)
    assert bits(other.run(10, step_size)) == bits(first)


def test_simulate_fmu_continues_from_a_serialized_state(fmu_dir, model, slaves, step_size, stop_time):
    """fmpy's own restart path: simulate_fmu(fmu_state=bytes) sets the state right after instantiation and goes on
    without initializing. It must continue exactly as the instance the state came from does on the same
    communication points (fmpy's grid t0 + k*h)."""
    from fmpy.simulation import isclose

    names = ["vault.hMax", "vault.xAtHMax", "mass.x", "mass.y", "vault.releaseTime"]
    s = slaves().init(stop_time=stop_time)
    n = 40
    for k in range(n):  # fmpy's grid of the full run
        t, t_next = k * step_size, (k + 1) * step_size
        s.fmu.doStep(t, t_next - t)
    t0 = n * step_size
    blob = _serialize(s)
    rest = simulate_fmu(fmu_dir, model_description=model.md, output=names, fmu_state=blob, start_time=t0,
                        stop_time=stop_time)
    time, k = t0, 0
    while not (time > stop_time or isclose(time, stop_time)):
        t_next = t0 + (k + 1) * step_size
        if t_next > stop_time and not isclose(t_next, stop_time):
            t_next = stop_time
        s.fmu.doStep(time, t_next - time)
        time, k = t_next, k + 1
    assert rest["time"][-1] == time
    for name in names:
        assert bits([rest[name][-1]]) == bits([s.get(name)]), name


def test_serialized_state_continues_bit_identically_in_another_process(fmu_dir, model, slaves, step_size, tmp_path):
    s = slaves().init()
    s.run(25, step_size)
    t_saved = s.time
    blob = _serialize(s)
    first = s.run(25, step_size)
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(blob)
    out = tmp_path / "out.json"
    p = subprocess.run(
        [sys.executable, os.path.join(HERE, "continue_state.py"), fmu_dir, str(state_file), "25", repr(step_size),
         repr(t_saved), str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    second = json.loads(out.read_text())
    assert bits(first).hex() == second["bits"]


@pytest.mark.parametrize("damage", ["truncated", "extended", "empty", "garbage", "foreign_guid", "bad_magic"])
def test_a_damaged_serialized_state_is_rejected(slaves, model, step_size, damage):
    s = slaves().init()
    s.run(5, step_size)
    blob = _serialize(s)
    before = s.outputs()
    guid = model.md.guid.encode()
    if damage == "truncated":
        bad = blob[: len(blob) // 2]
    elif damage == "extended":
        bad = blob + b"\0"
    elif damage == "empty":
        bad = b""
    elif damage == "garbage":
        bad = bytes((i * 37 + 11) % 256 for i in range(len(blob)))
    elif damage == "foreign_guid":
        assert guid in blob, "the serialized state should carry the GUID in its header"
        i = blob.index(guid) + 1
        bad = blob[:i] + bytes([blob[i] ^ 0x01]) + blob[i + 1 :]
    else:
        bad = bytes([blob[0] ^ 0xFF]) + blob[1:]
    with pytest.raises(FMICallException) as e:
        if damage == "empty":
            state = ctypes.c_void_p()
            buf = ctypes.create_string_buffer(1)
            status = s.raw("fmi2DeSerializeFMUstate", s.fmu.component, buf, 0, ctypes.byref(state))
            raise FMICallException("fmi2DeSerializeFMUstate", status) if status != fmi2OK else AssertionError()
        s.fmu.deSerializeFMUstate(bad)
    assert e.value.status == fmi2Error
    assert s.log.errors(), "the FMU should say what was wrong with the buffer"
    assert bits(s.outputs()) == bits(before)


# --- reset, instances, threads -----------------------------------------------------------------------------------


def test_reset_returns_to_the_freshly_instantiated_state(slaves, model, step_size):
    e = "pole.E"
    e0 = float(model.variable(e).start)
    fresh = slaves().init()
    expected = fresh.run(20, step_size)

    s = slaves()
    s.init({e: 0.85 * e0})
    s.run(7, step_size)
    s.fmu.reset()
    s.time = 0.0
    s.init()
    assert s.get(e) == e0, "fmi2Reset must restore the start values"
    assert bits(s.run(20, step_size)) == bits(expected)


def test_reset_after_terminate_and_after_an_error(slaves, step_size):
    fresh = slaves().init()
    expected = fresh.run(5, step_size)
    s = slaves().init()
    s.run(3, step_size)
    s.fmu.terminate()
    s.fmu.reset()
    s.time = 0.0
    s.init()
    assert bits(s.run(5, step_size)) == bits(expected)
    with pytest.raises(FMICallException):
        s.fmu.enterInitializationMode()  # illegal: puts the instance into the error state
    s.fmu.reset()
    s.time = 0.0
    s.init()
    assert bits(s.run(5, step_size)) == bits(expected)


def test_two_instances_in_two_threads(fmu_dir, model, step_size):
    e = "vaulter.takeoffSpeed"
    e0 = float(model.variable(e).start)
    values = [0.97 * e0, 1.03 * e0]
    n = 60

    def sequential(ev):
        with Slave(fmu_dir, model) as s:
            return bits(s.init({e: ev}).run(n, step_size))

    expected = [sequential(v) for v in values]
    barrier = threading.Barrier(2)
    got: list = [None, None]
    errors: list = []

    def worker(i):
        try:
            with Slave(fmu_dir, model, name=f"thread{i}") as s:
                s.init({e: values[i]})
                barrier.wait(timeout=60)
                got[i] = bits(s.run(n, step_size))
        except Exception as ex:  # pragma: no cover - reported below
            errors.append(ex)

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=600)
    assert not errors, errors
    assert got == expected
    assert expected[0] != expected[1]


def test_instances_are_independent(slaves, model, step_size):
    e = "pole.E"
    a = slaves(name="a").init()
    b = slaves(name="b").init({e: 0.8 * float(model.variable(e).start)})
    ra = a.run(10, step_size)
    b.run(10, step_size)
    c = slaves(name="c").init()
    assert bits(c.run(10, step_size)) == bits(ra)


def test_many_instantiations(slaves, model, fmu_dir):
    import pathlib

    s = slaves()
    uri = pathlib.Path(fmu_dir, "resources").as_uri().encode()
    for i in range(1000):
        c = s.fmu.fmi2Instantiate(f"many{i}".encode(), fmi2CoSimulation, model.md.guid.encode(), uri,
                                  ctypes.byref(s.log.callbacks), 0, 0)
        assert c
        s.fmu.fmi2FreeInstance(c)


# --- instantiation errors ----------------------------------------------------------------------------------------


def _instantiate_raw(s: Slave, fmu_dir, name=b"x", kind=fmi2CoSimulation, guid=None):
    import pathlib

    uri = pathlib.Path(fmu_dir, "resources").as_uri().encode()
    return s.fmu.fmi2Instantiate(name, kind, (guid or s.model.md.guid).encode(), uri, ctypes.byref(s.log.callbacks),
                                 0, 0)


def test_wrong_guid_is_refused(slaves, fmu_dir):
    s = slaves()
    assert not _instantiate_raw(s, fmu_dir, guid="{00000000-0000-0000-0000-000000000000}")
    assert s.logged("guid", min_status=3), s.log.text()


def test_empty_instance_name_is_refused(slaves, fmu_dir):
    s = slaves()
    assert not _instantiate_raw(s, fmu_dir, name=b"")
    assert s.log.errors(), s.log.text()


def test_model_exchange_is_refused(slaves, fmu_dir):
    s = slaves()
    assert not _instantiate_raw(s, fmu_dir, kind=fmi2ModelExchange)
    assert s.log.errors(), s.log.text()


# --- the state machine -------------------------------------------------------------------------------------------


def _instantiated(s):
    pass


def _init_mode(s):
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()


def _step_complete(s):
    s.init()


def _terminated(s):
    s.init()
    s.fmu.doStep(0.0, 0.01)
    s.fmu.terminate()


ILLEGAL = [
    # (state, call, FMI function name)
    ("instantiated", lambda s: s.fmu.doStep(0.0, 0.01), "fmi2DoStep"),
    ("instantiated", lambda s: s.fmu.exitInitializationMode(), "fmi2ExitInitializationMode"),
    ("instantiated", lambda s: s.fmu.terminate(), "fmi2Terminate"),
    ("instantiated", lambda s: s.fmu.getBooleanStatus(3), "fmi2GetBooleanStatus"),
    ("instantiated", lambda s: s.get("vault.hMax"), "fmi2GetReal"),
    ("initMode", lambda s: s.fmu.getRealOutputDerivatives([s.model.vr("mass.x")], [1]),
     "fmi2GetRealOutputDerivatives"),
    ("initMode", lambda s: s.fmu.doStep(0.0, 0.01), "fmi2DoStep"),
    ("initMode", lambda s: s.fmu.setupExperiment(startTime=0.0), "fmi2SetupExperiment"),
    ("initMode", lambda s: s.fmu.enterInitializationMode(), "fmi2EnterInitializationMode"),
    ("initMode", lambda s: s.fmu.terminate(), "fmi2Terminate"),
    ("stepComplete", lambda s: s.fmu.setupExperiment(startTime=0.0), "fmi2SetupExperiment"),
    ("stepComplete", lambda s: s.fmu.enterInitializationMode(), "fmi2EnterInitializationMode"),
    ("stepComplete", lambda s: s.fmu.exitInitializationMode(), "fmi2ExitInitializationMode"),
    ("terminated", lambda s: s.fmu.doStep(0.01, 0.01), "fmi2DoStep"),
    ("terminated", lambda s: s.fmu.enterInitializationMode(), "fmi2EnterInitializationMode"),
    ("terminated", lambda s: s.fmu.setupExperiment(startTime=0.0), "fmi2SetupExperiment"),
    ("terminated", lambda s: s.fmu.terminate(), "fmi2Terminate"),
    ("terminated", lambda s: s.set("input.xRel", 0.0), "fmi2SetReal"),
    ("terminated", lambda s: s.fmu.setRealInputDerivatives([s.model.vr("input.xRel")], [1], [0.0]),
     "fmi2SetRealInputDerivatives"),
]
SETUP = {"instantiated": _instantiated, "initMode": _init_mode, "stepComplete": _step_complete,
         "terminated": _terminated}


@pytest.mark.parametrize("state,call,function", ILLEGAL, ids=[f"{a}-{c}" for a, _, c in ILLEGAL])
def test_illegal_call_sequence(slaves, state, call, function):
    s = slaves()
    SETUP[state](s)
    s.log.clear()
    with pytest.raises(FMICallException) as e:
        call(s)
    assert e.value.status == fmi2Error
    hits = s.logged("Illegal call sequence", min_status=3)
    assert hits, f"nothing logged 'Illegal call sequence': {s.log.text()}"
    assert any(function in r.message for r in hits), s.log.text()


def test_communication_point_must_match_the_instance_time(slaves, step_size):
    s = slaves().init()
    s.step(step_size)
    assert s.do_step_status(0.5, step_size) == fmi2Error
    assert s.log.errors()


def test_negative_or_zero_step_is_an_error(slaves):
    s = slaves().init()
    assert s.do_step_status(0.0, -0.01) == fmi2Error
    s2 = slaves().init()
    assert s2.do_step_status(0.0, 0.0) == fmi2Error


# --- bad arguments -----------------------------------------------------------------------------------------------

BAD_VR = 987654321


@pytest.mark.parametrize("getter", ["getReal", "getInteger", "getBoolean"])
def test_unknown_value_reference_in_get(slaves, getter):
    s = slaves().init()
    with pytest.raises(FMICallException):
        getattr(s.fmu, getter)([BAD_VR])
    assert s.logged(str(BAD_VR), min_status=3), s.log.text()


@pytest.mark.parametrize("setter,value", [("setReal", 1.0), ("setInteger", 1), ("setBoolean", True)])
def test_unknown_value_reference_in_set(slaves, setter, value):
    s = slaves()
    with pytest.raises(FMICallException):
        getattr(s.fmu, setter)([BAD_VR], [value])
    assert s.logged(str(BAD_VR), min_status=3), s.log.text()


def test_null_arrays_and_null_instance_are_errors_not_crashes(fmu_dir):
    """Run in a subprocess: a crash there fails this test instead of killing the test session."""
    code = r"""
import ctypes, os, sys
lib = ctypes.CDLL(os.path.join(sys.argv[1], "binaries", "linux64", "PoleVault.so"))
lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
lib.fmi2GetReal.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
lib.fmi2Reset.argtypes = [ctypes.c_void_p]
lib.fmi2Terminate.argtypes = [ctypes.c_void_p]
lib.fmi2FreeInstance.argtypes = [ctypes.c_void_p]
lib.fmi2FreeInstance.restype = None
print(lib.fmi2DoStep(None, 0.0, 0.01, 1), lib.fmi2GetReal(None, None, 1, None), lib.fmi2Reset(None),
      lib.fmi2Terminate(None))
lib.fmi2FreeInstance(None)
"""
    p = subprocess.run([sys.executable, "-c", code, fmu_dir], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert [int(x) for x in p.stdout.split()] == [fmi2Error] * 4


def test_null_value_array_with_values_is_an_error(slaves, model):
    s = slaves().init()
    h = model.vr("vault.hMax")
    arr = (ctypes.c_uint * 1)(h)
    assert s.raw("fmi2GetReal", s.fmu.component, arr, 1, None) == fmi2Error
    assert s.raw("fmi2GetReal", s.fmu.component, None, 1, None) == fmi2Error
    assert s.raw("fmi2GetReal", s.fmu.component, None, 0, None) == fmi2OK


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_parameter_is_refused(slaves, model, value):
    e = "pole.E"
    s = slaves()
    with pytest.raises(FMICallException):
        s.set(e, value)
    assert s.logged(e, min_status=3), s.log.text()
    s.fmu.reset()  # an fmi2Error puts the instance into the error state; fmi2Reset leaves it
    s.init()
    assert s.get(e) == float(model.variable(e).start)


def test_non_finite_input_is_refused(slaves, model):
    x_in = "input.xRel"
    s = slaves().init()
    before = s.get(x_in)
    with pytest.raises(FMICallException):
        s.set(x_in, math.nan)
    assert s.logged(x_in, min_status=3), s.log.text()
    assert bits([s.get(x_in)]) == bits([before])


def test_fixed_parameter_cannot_be_set_after_initialization(slaves, model):
    e = "pole.E"
    s = slaves().init()
    with pytest.raises(FMICallException):
        s.set(e, 40e9)
    assert s.logged(e, min_status=3), s.log.text()


def test_outputs_cannot_be_set(slaves, model):
    h = "vault.hMax"
    s = slaves().init()
    with pytest.raises(FMICallException):
        s.set(h, 1.0)
    assert s.logged(h, min_status=3), s.log.text()


def test_out_of_range_parameter_is_refused_with_its_name(slaves, model):
    e = "pole.E"
    s = slaves()
    try:
        s.set(e, -1.0)
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
    except FMICallException:
        pass
    else:
        pytest.fail("a negative Young's modulus was accepted")
    assert s.logged(e, min_status=3) or s.logged("youngs", min_status=3), s.log.text()


# --- a step that fails ------------------------------------------------------------------------------------------


def _discarding_instance(slaves, model, how):
    """An initialized instance and a (t, h) whose fmi2DoStep the engine cannot do."""
    if how == "huge_time_step":
        # internal steps of up to 10 s over a 2 s communication step: Newton fails even after the step cuts
        s = slaves().init({"solver.timeStep": 10.0})
        return s, 2.0
    s = _external(slaves, model)
    s.set("input.xRel", s.get("vaulter.xRel") + 100.0)  # a jump the connector cannot follow
    return s, 0.01


@pytest.mark.parametrize("how", ["huge_time_step", "impossible_input"])
def test_failing_step_gives_discard_and_the_instance_recovers(slaves, model, step_size, how):
    """fmi2DoStep returns fmi2Discard with the state as it was before the step and fmi2LastSuccessfulTime at the
    start of the step; the instance is in stepFailed (fmi2DoStep illegal) and recovers by restoring a state saved
    before the step, then continues with a smaller communication step."""
    s, h = _discarding_instance(slaves, model, how)
    saved = s.fmu.getFMUstate()
    before = s.outputs()
    status = s.do_step_status(0.0, h)
    assert status == fmi2Discard, f"fmi2DoStep returned {status}: {s.log.text()}"
    assert any(r.status == fmi2Discard for r in s.log.records), f"the FMU should say why: {s.log.text()}"
    assert s.last_successful_time() == 0.0
    s.terminated()  # answers (fmpy asks it after a discard)
    assert bits(s.outputs()) == bits(before), "a discarded step must leave the state untouched"
    s.log.clear()
    assert s.do_step_status(0.0, h) == fmi2Error, "fmi2DoStep is illegal in stepFailed"
    assert s.logged("Illegal call sequence", "fmi2DoStep"), s.log.text()
    # recovery from a saved state
    s.fmu.setFMUstate(saved)
    s.fmu.freeFMUstate(saved)
    if how == "impossible_input":
        s.set("input.xRel", s.get("vaulter.xRel"))
    small = step_size / 10
    for _ in range(5):
        assert s.do_step_status(s.time, small) == fmi2OK, s.log.text()
        s.time += small
    assert s.last_successful_time() == pytest.approx(s.time, abs=1e-12)


def test_simulate_fmu_stops_cleanly_at_a_discard(fmu_dir, model):
    """fmpy asks fmi2GetBooleanStatus(fmi2Terminated) after fmi2Discard; the FMU answers true, so fmpy stops
    cleanly at the last successful time, and the message reaches the logger."""
    run = pf.simulate(fmu_dir, model=model, start_values={"solver.timeStep": 10.0}, output_interval=2.0,
                      output=["vault.hMax"])
    assert run.result["time"][-1] < float(model.md.defaultExperiment.stopTime)
    assert run.log.errors()


# --- external inputs and their derivatives -------------------------------------------------------------------------


def _external(slaves, model, **kw):
    """An initialized instance in external motion mode whose inputs hold the relative position it starts with."""
    src = "vaulter.motionSource"
    var = model.variable(src)
    external = 2
    if var.declaredType is not None and var.declaredType.items:
        items = {it.name.lower(): int(it.value) for it in var.declaredType.items}
        external = next(v for k, v in items.items() if "extern" in k)
    s = slaves(**kw)
    s.init({src: external})
    s.set("input.xRel", s.get("vaulter.xRel"))
    s.set("input.yRel", s.get("vaulter.yRel"))
    return s


def test_input_derivatives_interpolate_inside_a_step(slaves, model, step_size):
    if not model.md.coSimulation.canInterpolateInputs:
        pytest.fail("canInterpolateInputs should be true")
    x_in, y_in = "input.xRel", "input.yRel"
    vx, vy = model.vr(x_in), model.vr(y_in)
    rate = 0.2  # m/s, a slow, feasible change of the relative position
    a = _external(slaves, model, name="a")
    x0, y0 = a.get(x_in), a.get(y_in)
    a.fmu.setRealInputDerivatives([vx, vy], [1, 1], [rate, -rate])
    a.step(2 * step_size)
    one_step = a.outputs()

    b = _external(slaves, model, name="b")
    b.fmu.setRealInputDerivatives([vx, vy], [1, 1], [rate, -rate])
    b.step(step_size)
    b.set(x_in, x0 + rate * step_size)
    b.set(y_in, y0 - rate * step_size)
    b.fmu.setRealInputDerivatives([vx, vy], [1, 1], [rate, -rate])
    b.step(step_size)
    np.testing.assert_allclose(b.outputs(), one_step, rtol=1e-9, atol=1e-12)

    c = _external(slaves, model, name="c")
    c.step(2 * step_size)
    assert c.outputs() != one_step, "the input derivative had no effect"


def test_input_derivatives_of_a_non_input_are_refused(slaves, model):
    s = slaves().init()
    e = model.vr("pole.E")
    with pytest.raises(FMICallException):
        s.fmu.setRealInputDerivatives([e], [1], [1.0])
    assert s.log.errors()


def test_input_derivative_of_order_zero_is_refused(slaves, model):
    s = slaves().init()
    x = model.vr("input.xRel")
    with pytest.raises(FMICallException):
        s.fmu.setRealInputDerivatives([x], [0], [1.0])


def test_output_derivatives(slaves, model, step_size):
    s = slaves().init()
    s.run(10, step_size)
    mx, vx = "mass.x", "mass.vx"
    order = int(model.md.coSimulation.maxOutputDerivativeOrder or 0)
    if order >= 1:
        d = s.fmu.getRealOutputDerivatives([model.vr(mx)], [1])[0]
        assert d == pytest.approx(s.get(vx), rel=1e-9, abs=1e-12)
    else:
        with pytest.raises(FMICallException):
            s.fmu.getRealOutputDerivatives([model.vr(mx)], [1])
        assert s.log.errors()


def test_directional_derivative_matches_its_capability(slaves, model):
    s = slaves().init()
    h = model.vr("vault.hMax")
    e = model.vr("pole.E")
    if model.md.coSimulation.providesDirectionalDerivative:
        s.fmu.getDirectionalDerivative([h], [e], [1.0])
    else:
        with pytest.raises(FMICallException):
            s.fmu.getDirectionalDerivative([h], [e], [1.0])
        assert s.log.errors()


def test_cancel_step_matches_its_capability(slaves, model):
    s = slaves().init()
    if not model.md.coSimulation.canRunAsynchronuously:
        with pytest.raises(FMICallException):
            s.fmu.cancelStep()
        assert s.log.errors()


def test_status_after_a_normal_step(slaves, step_size):
    s = slaves().init()
    s.step(step_size)
    assert s.last_successful_time() == pytest.approx(step_size, abs=1e-15)
    assert s.terminated() is False


# --- logging -----------------------------------------------------------------------------------------------------


def test_unknown_log_category_is_an_error(slaves):
    s = slaves()
    with pytest.raises(FMICallException):
        s.fmu.setDebugLogging(True, ["logNoSuchCategory"])
    assert s.logged("logNoSuchCategory", min_status=3), s.log.text()


def test_declared_categories_are_accepted(slaves, model):
    declared = [c.name for c in model.md.logCategories]
    for c in ("logStatusError", "logStatusWarning", "logEvents", "logSolver"):
        assert c in declared
    s = slaves()
    s.fmu.setDebugLogging(True, declared)
    s.fmu.setDebugLogging(False, [])


def _run_to_release(s, model, step_size, limit=400):
    released = "vault.released"
    for _ in range(limit):
        s.step(step_size)
        if s.get(released):
            return True
    return False


def test_logging_off_logs_no_events(slaves, model, step_size):
    s = slaves(logging_on=False).init()
    assert _run_to_release(s, model, step_size)
    assert [r for r in s.log.records if r.category in ("logEvents", "logSolver")] == []


def test_only_enabled_categories_are_logged(slaves, model, step_size):
    s = slaves()
    s.fmu.setDebugLogging(True, ["logEvents"])
    s.init()
    assert _run_to_release(s, model, step_size)
    cats = {r.category for r in s.log.records}
    assert "logEvents" in cats, s.log.text()
    assert "logSolver" not in cats
    assert s.logged("release"), "the pole release should be logged as an event"
    declared = {c.name for c in model.md.logCategories}
    assert cats <= declared, f"messages in undeclared categories: {cats - declared}"


def test_all_categories_when_none_is_named(slaves, model, step_size):
    s = slaves()
    s.fmu.setDebugLogging(True, [])
    s.init()
    s.run(5, step_size)
    cats = {r.category for r in s.log.records}
    assert "logSolver" in cats, s.log.text()
