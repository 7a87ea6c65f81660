"""The vault as a system: PoleVault.fmu and Vaulter.fmu coupled through an SSP 1.0 file, run in libcosim (the
Open Simulation Platform's engine, `libcosimpy`) or in fmpy's `simulate_ssp`.

    polevault-cosim build-ssp                      # systems/*.ssd + the built FMUs -> $CARGO_TARGET_DIR/cosim/*.ssp
    polevault-cosim run [--engine libcosim|fmpy] [--system vault|polevault] [--step 1e-3] [--set Comp.var=VALUE]
                        [--png results/cosim_vault.png] [--csv results/cosim_history.csv]

The SSD sources are committed in systems/; the .ssp archives contain the FMUs and are generated (`build_ssp`):
SystemStructure.ssd at the top, the FMUs under resources/. Before zipping, every connector and parameter binding is
checked against the FMUs' model descriptions (name, causality, type), and the SSD against the SSP 1.0 schema.

What each engine takes from the file (measured with libcosimpy 0.0.6 and fmpy 0.3.32; see docs/coupling.md, "The
vault as a system"):
- libcosim reads the components, their typed connectors (ssc:Real/Integer/Boolean/String; Enumeration and Binary
  are refused), the connections (with ssc:LinearTransformation), the first inline or .ssv parameter set of each
  component, and the step from the DefaultExperiment's OSP annotation (osp:FixedStepAlgorithm baseStepSize). It
  ignores FMI 2 Enumeration variables entirely (warning "Enumeration variable type not supported ... will be
  ignored"): a binding of one is dropped with a warning, so it cannot set vaulter.motionSource.
- fmpy's simulate_ssp validates the SSD against the SSP 1.0 schema and reads components, connectors and
  connections, but applies neither the parameter bindings (only a `parameter_set` argument, names prefixed with
  the component), nor the DefaultExperiment (stop 1 s and step stop/100 unless given), nor linear
  transformations; every connector starts at 0.0, so each FMU's first doStep gets 0 on every connected input; a
  Boolean parameter is set to `value != 0.0` of its text (so "false" is true); its time column is the start of
  each step while the values are those after it. `run_fmpy` passes the SSD's bindings as the parameter set
  (Booleans as 1.0/0.0), the DefaultExperiment's stop and step, and, for coupled systems, seeds the connectors
  with the sources' values after initialisation (`seed_inputs`) as an FMI master does; the stepping loop is fmpy's.

Besides the SSD's connectors both runners record RECORDED (PoleVault.fmu's tip.angle and its valid band
vault.validXMin/Max) of every component whose FMU has them: the drawing takes the tip frame's angle ψ and the band
from the FMU, not from the SSD or a reconstruction.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time as _time
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field

import numpy as np

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}

# Connector types of the SSD and the FMI 2 types they may stand for.
_FMI_TYPES = {"Real": {"Real"}, "Integer": {"Integer"}, "Boolean": {"Boolean"}, "String": {"String"}}

# Outputs and calculated parameters of the FMUs that every run records (per component whose FMU has them) besides
# the SSD's connectors: the drawing's tip frame and valid band. Their values are the FMU's, never reconstructed.
RECORDED = ("tip.angle", "vault.validXMin", "vault.validXMax")


def repo_root() -> pathlib.Path:
    """The repository (two levels above this package)."""
    return pathlib.Path(__file__).resolve().parents[2]


def target_dir() -> pathlib.Path:
    """Where cargo (and so fmu-pack) writes: CARGO_TARGET_DIR if set, relative to the repository like cargo's."""
    return repo_root() / os.environ.get("CARGO_TARGET_DIR", "target")


def systems_dir() -> pathlib.Path:
    return repo_root() / "systems"


def default_fmu(name: str) -> pathlib.Path:
    """Where an FMU of this workspace is: $POLEVAULT_FMU / $VAULTER_FMU if set, else $CARGO_TARGET_DIR/fmu/NAME.fmu."""
    env = os.environ.get({"PoleVault": "POLEVAULT_FMU", "Vaulter": "VAULTER_FMU"}.get(name, name.upper() + "_FMU"))
    return pathlib.Path(env) if env else target_dir() / "fmu" / f"{name}.fmu"


# --- the SSD ---------------------------------------------------------------------------------------------------
@dataclass
class Connector:
    name: str
    kind: str
    type: str


@dataclass
class Component:
    name: str
    source: str  # e.g. resources/PoleVault.fmu
    connectors: list[Connector] = field(default_factory=list)
    parameters: list[tuple[str, str, str]] = field(default_factory=list)  # (name, ssv type, value text)

    @property
    def fmu_name(self) -> str:
        return pathlib.PurePosixPath(self.source).name


@dataclass
class SystemDescription:
    """What this module reads from an SSD: components, connections, default experiment."""

    path: pathlib.Path
    name: str
    components: list[Component]
    connections: list[tuple[str, str, str, str]]  # (start element, start connector, end element, end connector)
    start_time: float
    stop_time: float | None
    step_size: float | None

    @classmethod
    def read(cls, path) -> "SystemDescription":
        path = pathlib.Path(path)
        if path.suffix == ".ssp":
            with zipfile.ZipFile(path) as z:
                root = ET.fromstring(z.read("SystemStructure.ssd"))
        else:
            root = ET.parse(path).getroot()
        system = root.find("ssd:System", NS)
        comps = []
        for c in system.findall("ssd:Elements/ssd:Component", NS):
            comp = Component(c.get("name"), c.get("source"))
            for k in c.findall("ssd:Connectors/ssd:Connector", NS):
                t = next((child.tag.split("}")[1] for child in k if child.tag.startswith("{" + NS["ssc"])), None)
                comp.connectors.append(Connector(k.get("name"), k.get("kind"), t))
            for p in c.findall("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                               "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", NS):
                v = next(iter(p))
                comp.parameters.append((p.get("name"), v.tag.split("}")[1], v.get("value")))
            comps.append(comp)
        conns = [
            (k.get("startElement"), k.get("startConnector"), k.get("endElement"), k.get("endConnector"))
            for k in system.findall("ssd:Connections/ssd:Connection", NS)
        ]
        de = root.find("ssd:DefaultExperiment", NS)
        start = float(de.get("startTime", 0.0)) if de is not None else 0.0
        stop = float(de.get("stopTime")) if de is not None and de.get("stopTime") is not None else None
        fsa = root.find("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
        step = float(fsa.get("baseStepSize")) if fsa is not None else None
        return cls(path, root.get("name"), comps, conns, start, stop, step)

    def component(self, name: str) -> Component:
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(name)


def check_against_fmus(sd: SystemDescription, fmus: dict[str, pathlib.Path]) -> list[str]:
    """Every problem of the SSD against the FMUs' model descriptions (empty: consistent)."""
    from fmpy import read_model_description

    problems = []
    variables = {}
    for comp in sd.components:
        md = read_model_description(str(fmus[comp.fmu_name]), validate=False)
        vs = {v.name: v for v in md.modelVariables}
        variables[comp.name] = vs
        for k in comp.connectors:
            v = vs.get(k.name)
            if v is None:
                problems.append(f"{comp.name}.{k.name}: no such variable in {comp.fmu_name}")
                continue
            want = {"input": {"input"}, "output": {"output"}, "parameter": {"parameter"},
                    "calculatedParameter": {"calculatedParameter"}}.get(k.kind, {k.kind})
            if v.causality not in want:
                problems.append(f"{comp.name}.{k.name}: connector kind {k.kind}, variable causality {v.causality}")
            if v.type not in _FMI_TYPES.get(k.type, set()):
                problems.append(f"{comp.name}.{k.name}: connector type {k.type}, variable type {v.type}"
                                + (" (libcosim cannot connect FMI Enumerations)" if v.type == "Enumeration" else ""))
        for name, t, value in comp.parameters:
            v = vs.get(name)
            if v is None:
                problems.append(f"{comp.name}: parameter {name} is not a variable of {comp.fmu_name}")
            elif v.causality not in ("parameter", "input"):
                problems.append(f"{comp.name}: parameter {name} has causality {v.causality}")
            elif v.type == "Enumeration" and t != "Integer":
                problems.append(f"{comp.name}: parameter {name} is an Enumeration: give it as ssv:Integer (fmpy "
                                "sets it with setInteger(int(value)); libcosim panics on ssv:Enumeration)")
    for se, sc, ee, ec in sd.connections:
        for el, cn, kind in ((se, sc, "output"), (ee, ec, "input")):
            try:
                comp = sd.component(el)
            except KeyError:
                problems.append(f"connection {se}.{sc} -> {ee}.{ec}: no component {el}")
                continue
            k = next((k for k in comp.connectors if k.name == cn), None)
            if k is None:
                problems.append(f"connection {se}.{sc} -> {ee}.{ec}: {el} declares no connector {cn}")
            elif k.kind != kind:
                problems.append(f"connection {se}.{sc} -> {ee}.{ec}: {el}.{cn} is an {k.kind}, not an {kind}")
    return problems


def enumerations_as_integers(fmu, out) -> list[str]:
    """Copies an FMU with every Enumeration variable of its modelDescription.xml declared as an Integer (same start,
    min/max from the type's items), everything else byte for byte; returns the variables changed. FMI 2 reads and
    writes both with fmi2Get/SetInteger, so the FMU behaves the same; libcosim, which drops Enumeration variables,
    can then set them. A workaround, off by default (`build-ssp --enums-as-integers`)."""
    import re

    with zipfile.ZipFile(fmu) as z:
        md = z.read("modelDescription.xml").decode("utf-8")
        root = ET.fromstring(md)
        ranges = {}
        for t in root.iter("SimpleType"):
            e = t.find("Enumeration")
            if e is not None:
                vals = [int(i.get("value")) for i in e.findall("Item")]
                ranges[t.get("name")] = (min(vals), max(vals))
        changed = []

        def repl(m):
            lo, hi = ranges[m.group(1)]
            changed.append(m.group(0))
            start = f' start="{m.group(2)}"' if m.group(2) is not None else ""
            return f'<Integer{start} min="{lo}" max="{hi}"/>'

        md2 = re.sub(r'<Enumeration declaredType="([^"]+)"(?: start="([^"]*)")?\s*/>', repl, md)
        names = [v.get("name") for v in root.iter("ScalarVariable") if v.find("Enumeration") is not None]
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as w:
            for info in z.infolist():
                data = md2.encode("utf-8") if info.filename == "modelDescription.xml" else z.read(info)
                w.writestr(info, data)
    assert len(changed) == len(names)
    return names


def enumeration_bindings(ssd, fmus: dict[str, str | pathlib.Path] | None = None) -> list[str]:
    """The SSD's parameter bindings of FMI Enumeration variables ("Component.variable"), which libcosim drops."""
    from fmpy import read_model_description

    sd = SystemDescription.read(ssd)
    out = []
    for comp in sd.components:
        if not comp.parameters:
            continue
        given = (fmus or {}).get(comp.fmu_name)
        path = pathlib.Path(given) if given else default_fmu(pathlib.Path(comp.fmu_name).stem)
        if not path.is_file():
            continue
        types = {v.name: v.type for v in read_model_description(str(path), validate=False).modelVariables}
        out += [f"{comp.name}.{name}" for name, _, _ in comp.parameters if types.get(name) == "Enumeration"]
    return out


def build_ssp(ssd: str | pathlib.Path, out: str | pathlib.Path | None = None,
              fmus: dict[str, str | pathlib.Path] | None = None, enums_as_integers: bool = False) -> pathlib.Path:
    """Zips an SSD with the FMUs it names into an .ssp (SystemStructure.ssd + resources/NAME.fmu). `fmus` maps an
    FMU file name (PoleVault.fmu) to its path; by default `default_fmu`. Raises FileNotFoundError naming a missing
    FMU, ValueError listing every inconsistency between the SSD and the FMUs."""
    ssd = pathlib.Path(ssd)
    sd = SystemDescription.read(ssd)
    paths = {}
    for comp in sd.components:
        given = (fmus or {}).get(comp.fmu_name)
        p = pathlib.Path(given) if given else default_fmu(pathlib.Path(comp.fmu_name).stem)
        if not p.is_file():
            raise FileNotFoundError(f"{p} (component {comp.name} of {ssd.name}) does not exist: build it with "
                                    "`cargo run --release -p fmu-pack`")
        paths[comp.fmu_name] = p
    from fmpy.ssp.ssd import validate_tree

    validate_tree(ET_to_lxml(ssd), "SystemStructureDescription.xsd")
    problems = check_against_fmus(sd, paths)
    if problems:
        raise ValueError(f"{ssd} does not match the FMUs:\n  " + "\n  ".join(problems))
    out = pathlib.Path(out) if out else target_dir() / "cosim" / (ssd.stem + ".ssp")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".ssp.tmp")
    with tempfile.TemporaryDirectory() as work, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.write(ssd, "SystemStructure.ssd")
        for name, p in paths.items():
            if enums_as_integers:
                q = pathlib.Path(work) / name
                enumerations_as_integers(p, q)
                p = q
            z.write(p, f"resources/{name}")
    os.replace(tmp, out)
    return out


def ET_to_lxml(path: pathlib.Path):
    from lxml import etree

    return etree.parse(str(path)).getroot()


# --- results ---------------------------------------------------------------------------------------------------
@dataclass
class Result:
    """One run: `time` (the communication points after each step) and `values` keyed "Component.variable"."""

    engine: str
    system: str
    step_size: float
    time: np.ndarray
    values: dict[str, np.ndarray]
    wall_time: float

    def final(self, name: str):
        v = self.values[name][-1]
        return bool(v) if self.values[name].dtype == np.bool_ else float(v)

    def headline(self, component: str = "PoleVault") -> dict:
        return {
            "h_max": self.final(f"{component}.vault.hMax"),
            "x_at_h_max": self.final(f"{component}.vault.xAtHMax"),
            "valid": self.final(f"{component}.vault.valid"),
            "release_time": self.final(f"{component}.vault.releaseTime"),
        }

    def write_csv(self, path) -> None:
        names = list(self.values)
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["time"] + names)
            for i, t in enumerate(self.time):
                w.writerow([repr(float(t))] + [_fmt(self.values[n][i]) for n in names])


def _fmt(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return repr(float(v))


class CosimError(RuntimeError):
    """A run that an engine refused or stopped, with the engine's and the FMUs' messages."""


def _steps(start: float, stop: float, step: float) -> int:
    n = round((stop - start) / step)
    if n < 1 or abs(n * step - (stop - start)) > 1e-9 * max(1.0, stop):
        raise ValueError(f"the stop time {stop} is not a whole number of steps {step} after {start}")
    return n


@contextlib.contextmanager
def _output_to(path):
    """Redirects file descriptors 1 and 2 (libcosim's log goes to standard output) to `path` for the duration."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(path, "wb") as f:
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
    try:
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


def _libcosim_log(path) -> tuple[list[str], list[str]]:
    """libcosim's log lines: (the FMUs' discard/error messages, the warnings and errors to show)."""
    try:
        lines = pathlib.Path(path).read_text(errors="replace").splitlines()
    except OSError:
        return [], []
    fmu = [line[line.index("[FMI status="):] for line in lines
           if "[FMI status=discard" in line or "[FMI status=error" in line or "[FMI status=fatal" in line]
    shown = [line for line in lines if "[warning]" in line or "[error]" in line]
    return fmu, shown


# --- libcosim --------------------------------------------------------------------------------------------------
def run_libcosim(ssp, step_size: float | None = None, stop_time: float | None = None,
                 params: dict | None = None, record: list[str] | None = None, log_level: str = "WARNING") -> Result:
    """Runs an .ssp in libcosim (`CosimExecution.from_ssp_file`), stepping one communication step at a time and
    reading every connector of the SSD and the RECORDED variables of the FMUs that have them (or `record`,
    "Component.variable") after each step with a last-value observer. `params` ("Component.variable" -> value) are set as initial values on top of the SSD's bindings. The
    step is the SSD's osp:FixedStepAlgorithm unless `step_size` is given; stop the SSD's stopTime unless given."""
    from libcosimpy import CosimLogging

    sd = SystemDescription.read(ssp)
    step = step_size or sd.step_size
    stop = stop_time if stop_time is not None else sd.stop_time
    if step is None or stop is None:
        raise ValueError("no step size or stop time: give them, or put them in the SSD's DefaultExperiment")
    n = _steps(sd.start_time, stop, step)
    # libcosim logs to standard output, and an FMU's discard message at debug level only: log at debug into a file,
    # show its warnings and errors on stderr afterwards, and put the FMUs' messages into a CosimError
    CosimLogging.log_output_level(CosimLogging.CosimLogLevel.DEBUG)
    logfile = tempfile.NamedTemporaryFile(prefix="libcosim-", suffix=".log", delete=False).name
    try:
        with _output_to(logfile):
            try:
                return _run_libcosim(ssp, sd, step_size, step, n, params, record)
            finally:
                import gc

                gc.collect()  # the execution's destructor logs too
                CosimLogging.log_output_level(getattr(CosimLogging.CosimLogLevel, log_level))
    except CosimError as e:
        fmu, _ = _libcosim_log(logfile)
        raise CosimError(" | ".join([str(e).strip()] + fmu)) from e
    finally:
        _, shown = _libcosim_log(logfile)
        if log_level in ("WARNING", "INFO", "DEBUG", "TRACE"):
            for line in shown:
                print(line, file=sys.stderr)
        os.unlink(logfile)


def _run_libcosim(ssp, sd, step_size, step, n, params, record) -> Result:
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    t0 = _time.perf_counter()
    if step_size is None and sd.step_size is not None:
        ex = CosimExecution.from_ssp_file(str(ssp))
    else:
        ex = CosimExecution.from_ssp_file(str(ssp), step_size=round(step * 1e9))
    slaves = {info.name.decode(): info.index for info in ex.slave_infos()}
    variables = {}
    for name, index in slaves.items():
        for v in ex.slave_variables(index):
            variables[f"{name}.{v.name.decode()}"] = (index, v.reference, CosimVariableType(v.type))
    dropped = [f"{c.name}.{name} = {value}" for c in sd.components for name, _, value in c.parameters
               if f"{c.name}.{name}" not in variables]
    if dropped:
        raise CosimError(
            "libcosim dropped the SSD's parameter bindings " + ", ".join(dropped) + ": it ignores FMI 2 Enumeration "
            "variables (warning 'Enumeration variable type not supported'), so the system would not run as described")
    for key, value in (params or {}).items():
        if key not in variables:
            raise KeyError(f"{key}: no such variable in the libcosim execution (an FMI Enumeration? libcosim "
                           "ignores them)")
        index, vr, t = variables[key]
        ok = {
            CosimVariableType.REAL: lambda: ex.real_initial_value(index, vr, float(value)),
            CosimVariableType.INTEGER: lambda: ex.integer_initial_value(index, vr, int(value)),
            CosimVariableType.BOOLEAN: lambda: ex.boolean_initial_value(index, vr, bool(value)),
        }[t]()
        if not ok:
            raise CosimError(f"libcosim refused the initial value {key} = {value}: {get_last_error_message()}")
    if record:
        names = list(record)
    else:
        names = [f"{c.name}.{k.name}" for c in sd.components for k in c.connectors]
        names += [f"{c.name}.{x}" for c in sd.components for x in RECORDED
                  if f"{c.name}.{x}" in variables and f"{c.name}.{x}" not in names]
    missing = [k for k in names if k not in variables]
    if missing:
        raise KeyError(f"not variables of the libcosim execution: {missing}")
    groups: dict[tuple[int, CosimVariableType], list[str]] = {}
    for k in names:
        index, vr, t = variables[k]
        groups.setdefault((index, t), []).append(k)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    readers = {
        CosimVariableType.REAL: (obs.last_real_values, np.float64),
        CosimVariableType.INTEGER: (obs.last_integer_values, np.int32),
        CosimVariableType.BOOLEAN: (obs.last_boolean_values, np.bool_),
    }
    data = {k: np.empty(n, dtype=readers[variables[k][2]][1]) for k in names}
    vrs = {g: [variables[k][1] for k in ks] for g, ks in groups.items()}
    for i in range(n):
        if not ex.step():
            raise CosimError(f"libcosim stopped in the step from t = {sd.start_time + i * step:.6g} s: "
                             f"{get_last_error_message().strip()}")
        for (index, t), ks in groups.items():
            vals = readers[t][0](index, vrs[(index, t)])
            for k, v in zip(ks, vals):
                data[k][i] = v
    wall = _time.perf_counter() - t0
    times = sd.start_time + step * np.arange(1, n + 1)
    return Result("libcosim", sd.name, step, times, {k: data[k] for k in names}, wall)


# --- fmpy --------------------------------------------------------------------------------------------------------
def ssd_parameter_set(ssp, params: dict | None = None):
    """The SSD's parameter bindings (first set of each component) as one fmpy ParameterSet with names prefixed by the
    component, `params` ("Component.variable" -> value) on top; Booleans as 1.0 / 0.0 (fmpy sets `value != 0.0`)."""
    from fmpy.ssp.ssd import Parameter, ParameterSet

    sd = SystemDescription.read(ssp)
    values = {}
    for comp in sd.components:
        for name, t, value in comp.parameters:
            if t == "Boolean":
                value = 1.0 if value.strip().lower() in ("true", "1") else 0.0
            values[f"{comp.name}.{name}"] = value
    for k, v in (params or {}).items():
        values[k] = (1.0 if v else 0.0) if isinstance(v, bool) else v
    return ParameterSet(name="bindings", parameters=[Parameter(name=k, value=v) for k, v in values.items()])


class _FmpyLog:
    """The FMUs' messages during run_fmpy. simulate_ssp instantiates with fmpy's default callbacks, whose logger is
    fmpy's native proxy: it formats the message and calls one process-wide Python logger, the one registered last by
    `fmpy.logging.addLoggerProxy` -- after a simulate_fmu(logger=...) that is a callback freed when simulate_fmu
    returned, and the next message segfaults. run_fmpy therefore registers this one (kept alive here) first."""

    def __init__(self):
        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

        self.records: list[tuple[int, str]] = []
        self.echo = False
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = self._logger

    def _log(self, env, instance, status, category, message):
        text = f"{(instance or b'').decode('utf-8', 'replace')}: {(message or b'').decode('utf-8', 'replace')}"
        self.records.append((int(status), text))
        if self.echo:
            print(text)

    def install(self):
        from ctypes import byref

        from fmpy.logging import addLoggerProxy

        self.records.clear()
        self._callbacks.logger = self._logger  # addLoggerProxy replaced it with the proxy the last time
        addLoggerProxy(byref(self._callbacks))
        return self

    def problems(self) -> list[str]:
        return [t for st, t in self.records if st >= 1]


_fmpy_log: _FmpyLog | None = None


def fmpy_log() -> _FmpyLog:
    """The process's _FmpyLog, registered as fmpy's logger (records cleared): call before any fmpy run that
    instantiates with fmpy's default callbacks."""
    global _fmpy_log
    if _fmpy_log is None:
        _fmpy_log = _FmpyLog()
    return _fmpy_log.install()


@contextlib.contextmanager
def _recording(out: dict[str, list]):
    """Inside this context each component's do_step in fmpy's simulate_ssp also reads the RECORDED variables its
    FMU has (and that are not its connectors, which simulate_ssp records itself) into out["Component.variable"]."""
    from fmpy.ssp import simulation as sim

    orig_step = sim.do_step

    def do_step(component, time, step_size):
        orig_step(component, time, step_size)
        connectors = {k.name for k in component.connectors}
        for x in RECORDED:
            if x in component.variables and x not in connectors:
                out.setdefault(f"{component.name}.{x}", []).append(sim.get_value(component, x))

    sim.do_step = do_step
    try:
        yield
    finally:
        sim.do_step = orig_step


@contextlib.contextmanager
def _seeded_inputs(sd: SystemDescription):
    """fmpy's simulate_ssp starts every connector at 0.0, so an FMU's first doStep sees 0 on each connected input.
    Inside this context its first step instead takes every connected input from its source's value after
    initialisation, read from all sources before any FMU steps (the exchange an FMI master does after
    exitInitializationMode); the loop itself is fmpy's."""
    from fmpy.ssp import simulation as sim

    sources = {(ee, ec): (se, sc) for se, sc, ee, ec in sd.connections}
    components = {}
    state = {"seeded": False}
    orig_inst, orig_step = sim.instantiate_fmu, sim.do_step

    def instantiate_fmu(component, *args, **kwargs):
        orig_inst(component, *args, **kwargs)
        components[component.name] = component

    def do_step(component, time, step_size):
        if not state["seeded"]:
            state["seeded"] = True
            for comp in components.values():
                for k in comp.connectors:
                    src = sources.get((comp.name, k.name))
                    if k.kind == "input" and src is not None:
                        k.value = sim.get_value(components[src[0]], src[1])
        orig_step(component, time, step_size)

    sim.instantiate_fmu, sim.do_step = instantiate_fmu, do_step
    try:
        yield
    finally:
        sim.instantiate_fmu, sim.do_step = orig_inst, orig_step


def run_fmpy(ssp, step_size: float | None = None, stop_time: float | None = None, params: dict | None = None,
             seed_inputs: bool | None = None) -> Result:
    """Runs an .ssp with fmpy.ssp.simulation.simulate_ssp: the SSD's bindings (+ `params`) as the parameter set,
    the DefaultExperiment's stop and step unless given; `seed_inputs` (default: when the SSD has connections), see
    `_seeded_inputs`. Every connector is recorded, and the RECORDED variables of the FMUs that have them; the time
    column is corrected to the end of each step."""
    from fmpy.ssp.simulation import simulate_ssp

    sd = SystemDescription.read(ssp)
    step = step_size or sd.step_size
    stop = stop_time if stop_time is not None else sd.stop_time
    if step is None or stop is None:
        raise ValueError("no step size or stop time: give them, or put them in the SSD's DefaultExperiment")
    n = _steps(sd.start_time, stop, step)
    if seed_inputs is None:
        seed_inputs = bool(sd.connections)
    pset = ssd_parameter_set(ssp, params)
    log = fmpy_log()
    t0 = _time.perf_counter()
    ctx = _seeded_inputs(sd) if seed_inputs else contextlib.nullcontext()
    extra: dict[str, list] = {}
    try:
        with ctx, _recording(extra):
            # simulate_ssp steps while time < stop, adding up the step: half a step short gives exactly n steps
            r = simulate_ssp(str(ssp), start_time=sd.start_time, stop_time=sd.start_time + (n - 0.5) * step,
                             step_size=step, parameter_set=pset)
    except Exception as e:
        said = " | ".join(log.problems())
        raise CosimError(f"fmpy simulate_ssp failed: {type(e).__name__}: {e}" + (f" | {said}" if said else "")) from e
    wall = _time.perf_counter() - t0
    if len(r) != n:
        raise CosimError(f"fmpy simulate_ssp made {len(r)} steps, expected {n}")
    values = {k: np.asarray(r[k]) for k in r.dtype.names if k != "time"}
    values.update({k: np.asarray(x) for k, x in extra.items() if k not in values and len(x) == n})
    return Result("fmpy", sd.name, step, np.asarray(r["time"]) + step, values, wall)


def run(ssp, engine: str = "libcosim", **kwargs) -> Result:
    if engine == "libcosim":
        return run_libcosim(ssp, **kwargs)
    if engine == "fmpy":
        return run_fmpy(ssp, **kwargs)
    raise ValueError(f"unknown engine {engine!r} (libcosim, fmpy)")


# --- drawing -----------------------------------------------------------------------------------------------------
def _recorded(res: Result, name: str, what: str) -> np.ndarray:
    try:
        return res.values[name]
    except KeyError:
        comp, var = name.split(".", 1)
        raise CosimError(f"{what}: the run has no {name}: the FMU of component {comp} has no variable {var} (an FMU "
                         f"built before it had one); rebuild it with `cargo run --release -p fmu-pack`") from None


def tip_frame_angle(res: Result, pv: str = "PoleVault") -> np.ndarray:
    """The world angle ψ of the tip frame x2-y2 at every sample: PoleVault.fmu's output tip.angle (the pole's
    tangent at the upper tip, the frame of input.xRel/yRel and vaulter.xRel/yRel). CosimError if the run has none
    (an FMU from before the tip-frame outputs)."""
    return np.asarray(_recorded(res, f"{pv}.tip.angle", "the tip frame's angle"), dtype=float)


def valid_band(res: Result, pv: str = "PoleVault") -> tuple[float, float]:
    """PoleVault.fmu's valid band (vault.validXMin, vault.validXMax), m behind the box, as the run recorded it."""
    lo, hi = (_recorded(res, f"{pv}.{n}", "the valid band") for n in ("vault.validXMin", "vault.validXMax"))
    return float(lo[-1]), float(hi[-1])


# Vaulter.fmu's body points body.x/y[1..7] (tip frame, hands at the origin): hands, elbow, shoulder, crown, hip,
# knee, ankle. The six segments of Table 1 in chain order as (from, to) point numbers: forearm, upper arm, head
# (crown to the base of the neck at the shoulder, src/vault/body.rs), trunk, thigh, shank.
BODY_SEGMENTS = [(1, 2), (2, 3), (4, 3), (3, 5), (5, 6), (6, 7)]


def to_world(res: Result, x, y, psi: np.ndarray | None = None, pv: str = "PoleVault"):
    """Points (x, y) of the tip frame x2-y2 (hands at the origin), one per sample, in the world frame: tip + R(ψ) p."""
    psi = tip_frame_angle(res, pv) if psi is None else psi
    c, s = np.cos(psi), np.sin(psi)
    v = res.values
    return v[f"{pv}.tip.x"] + c * x - s * y, v[f"{pv}.tip.y"] + s * x + c * y


def segment_names(res: Result, component: str = "Vaulter") -> list[tuple[str, str, str, str]] | None:
    """The six segments as (x_from, y_from, x_to, y_to) names of recorded values, or None if the run has no body."""
    segs = [(f"{component}.body.x[{a}]", f"{component}.body.y[{a}]", f"{component}.body.x[{b}]",
             f"{component}.body.y[{b}]") for a, b in BODY_SEGMENTS]
    return segs if all(k in res.values for s in segs for k in s) else None


def draw(res: Result, png, every: float = 0.09, pv: str = "PoleVault", vaulter: str = "Vaulter") -> None:
    """The coupled vault: pole shapes and, at every `every` s, the six segments of the body (drawn in the tip frame
    and placed with the tip position and ψ, hands at the tip while connected; after the release the body keeps its
    last posture and is placed by its mass centre at the mass), the mass trajectory and h_max."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v = res.values
    psi = tip_frame_angle(res, pv)
    segs = segment_names(res, vaulter)
    released = v[f"{pv}.vault.released"].astype(bool)
    k_every = max(1, round(every / res.step_size))
    frames = list(range(0, len(res.time), k_every))
    if f"{pv}.vault.hMax" in v:
        # stop drawing a little after the apex
        h = v[f"{pv}.mass.y"]
        apex = int(np.argmax(h))
        frames = [i for i in frames if i <= apex + k_every]
    fig, ax = plt.subplots(figsize=(9, 9))
    cmap = plt.get_cmap("viridis")
    for j, i in enumerate(frames):
        c = cmap(j / max(1, len(frames) - 1))
        xs = [v[f"{pv}.pole.shape.x[{s}]"][i] for s in range(1, 12)]
        ys = [v[f"{pv}.pole.shape.y[{s}]"][i] for s in range(1, 12)]
        if not released[i] or j == 0 or not released[frames[j - 1]]:
            ax.plot(xs, ys, color="0.5", lw=1.5, alpha=0.8)
        if segs:
            cpsi, spsi = math.cos(psi[i]), math.sin(psi[i])
            if released[i]:
                com = np.array([v[f"{vaulter}.vaulter.xRel"][i], v[f"{vaulter}.vaulter.yRel"][i]])
                origin = np.array([v[f"{pv}.mass.x"][i], v[f"{pv}.mass.y"][i]]) - _rot(cpsi, spsi, com)
            else:
                origin = np.array([v[f"{pv}.tip.x"][i], v[f"{pv}.tip.y"][i]])
            for x1, y1, x2, y2 in segs:
                a = origin + _rot(cpsi, spsi, np.array([v[x1][i], v[y1][i]]))
                b = origin + _rot(cpsi, spsi, np.array([v[x2][i], v[y2][i]]))
                ax.plot([a[0], b[0]], [a[1], b[1]], color=c, lw=2.2, solid_capstyle="round")
        ax.plot(v[f"{pv}.mass.x"][i], v[f"{pv}.mass.y"][i], "o", color=c, ms=4)
    last = frames[-1] + 1
    ax.plot(v[f"{pv}.mass.x"][:last], v[f"{pv}.mass.y"][:last], "k--", lw=0.8, label="mass (COM)")
    hl = res.headline(pv)
    ax.axhline(hl["h_max"], color="r", lw=0.6)
    ax.annotate(f"h_max {hl['h_max']:.3f} m at x {hl['x_at_h_max']:.2f} m", (hl["x_at_h_max"], hl["h_max"]),
                textcoords="offset points", xytext=(5, 5), color="r")
    lo, hi = valid_band(res, pv)
    ax.axvspan(lo, hi, color="g", alpha=0.08, label=f"valid: {lo:g} ≤ x ≤ {hi:g} m")
    ax.plot([0], [0], "ks")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    body = "the six segments" if segs else "the mass (no Vaulter segments in this system)"
    ax.set_title(f"{res.system} in {res.engine}, {res.step_size * 1e3:g} ms step:\npole and {body} "
                 f"every {k_every * res.step_size:g} s", fontsize=10)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def _rot(c: float, s: float, p: np.ndarray) -> np.ndarray:
    return np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])


def compare_builtin(res: Result, params: dict | None = None) -> str:
    """The built-in vault (PoleVault.fmu alone through fmpy.simulate_fmu, the PoleVault parameters of `params`) at
    the run's communication step, and the run's differences from it."""
    from . import fmu as pf

    fmu = default_fmu("PoleVault")
    start = {k.split(".", 1)[1]: v for k, v in (params or {}).items() if k.startswith("PoleVault.")}
    ref = pf.simulate(pf.extract(str(fmu)), start_values=start, output_interval=res.step_size,
                      output=["vault.hMax", "vault.xAtHMax", "vault.valid", "vault.releaseTime"])
    hl = res.headline()
    h, x, rt = ref.final("vault.hMax"), ref.final("vault.xAtHMax"), ref.final("vault.releaseTime")
    return (f"built-in vault at the same step: h_max {h:.4f} m at x {x:.4f} m, valid {ref.final('vault.valid')}, "
            f"release {rt:.4f} s; this run - built-in: h_max {hl['h_max'] - h:+.4f} m, x {hl['x_at_h_max'] - x:+.4f} m, "
            f"release {hl['release_time'] - rt:+.4f} s")


# --- command line ------------------------------------------------------------------------------------------------
def _parse_set(items) -> dict:
    out = {}
    for item in items or []:
        k, _, v = item.partition("=")
        if not _:
            raise SystemExit(f"--set {item}: expected Component.variable=VALUE")
        low = v.strip().lower()
        out[k] = True if low == "true" else False if low == "false" else float(v)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="polevault-cosim", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd")
    b = sub.add_parser("build-ssp", help="zip systems/<system>.ssd with the built FMUs into $CARGO_TARGET_DIR/cosim/")
    b.add_argument("--system", action="append", help="vault, polevault (default: every systems/*.ssd)")
    b.add_argument("--fmu", action="append", default=[], metavar="NAME.fmu=PATH")
    b.add_argument("--out-dir")
    b.add_argument("--enums-as-integers", action="store_true",
                   help="declare the FMUs' Enumeration variables as Integers in the copies zipped (for libcosim)")
    r = sub.add_parser("run", help="build the .ssp if needed, run it, print the headline results, draw the PNG")
    r.add_argument("--system", default="vault")
    r.add_argument("--ssp", help="an .ssp to run instead of building systems/<system>.ssd")
    r.add_argument("--engine", default="libcosim", choices=["libcosim", "fmpy"])
    r.add_argument("--step", type=float, help="communication step, s (default: the SSD's)")
    r.add_argument("--stop", type=float, help="stop time, s (default: the SSD's)")
    r.add_argument("--set", action="append", metavar="Component.variable=VALUE")
    r.add_argument("--fmu", action="append", default=[], metavar="NAME.fmu=PATH")
    r.add_argument("--enums-as-integers", action="store_true", help="as for build-ssp (libcosim cannot set Enumerations)")
    r.add_argument("--compare", action="store_true",
                   help="also run PoleVault.fmu alone (built-in vaulter, fmpy simulate_fmu) at the same step and print "
                        "the differences")
    r.add_argument("--png", default="results/cosim_vault.png")
    r.add_argument("--csv", help="write every recorded value at every step")
    argv = list(argv if argv is not None else sys.argv[1:])
    if not argv or argv[0] not in ("build-ssp", "run", "-h", "--help"):
        argv = ["run"] + argv  # `polevault-cosim --engine fmpy` is `polevault-cosim run --engine fmpy`
    args = ap.parse_args(argv)
    fmus = {}
    for item in args.fmu:
        k, _, v = item.partition("=")
        fmus[k] = v
    try:
        if args.cmd == "build-ssp":
            names = args.system or sorted(p.stem for p in systems_dir().glob("*.ssd"))
            code = 0
            for name in names:
                out = pathlib.Path(args.out_dir) / f"{name}.ssp" if args.out_dir else None
                try:
                    print(build_ssp(systems_dir() / f"{name}.ssd", out, fmus, args.enums_as_integers))
                except FileNotFoundError as e:
                    print(f"{name}: not built: {e}", file=sys.stderr)
                    code = 1
            return code
        enums = args.enums_as_integers
        ssd = systems_dir() / f"{args.system}.ssd"
        if not args.ssp and args.engine == "libcosim" and not enums:
            dropped = enumeration_bindings(ssd, fmus)
            if dropped:
                enums = True
                print(f"note: libcosim ignores FMI Enumeration variables, and {', '.join(dropped)} is one: the .ssp "
                      "for libcosim declares the FMUs' Enumerations as Integers (--enums-as-integers)", file=sys.stderr)
        ssp = pathlib.Path(args.ssp) if args.ssp else build_ssp(
            ssd, target_dir() / "cosim" / (ssd.stem + ("_int" if enums else "") + ".ssp"), fmus, enums)
        res = run(ssp, args.engine, step_size=args.step, stop_time=args.stop, params=_parse_set(args.set))
    except (FileNotFoundError, ValueError, KeyError, CosimError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    hl = res.headline()
    print(f"{res.system} in {res.engine}, step {res.step_size:g} s, {len(res.time)} steps, {res.wall_time:.2f} s wall")
    print(f"h_max {hl['h_max']:.4f} m at x {hl['x_at_h_max']:.4f} m, valid {hl['valid']}, "
          f"release {hl['release_time']:.4f} s")
    if args.compare:
        print(compare_builtin(res, _parse_set(args.set)))
    if args.csv:
        os.makedirs(os.path.dirname(args.csv) or ".", exist_ok=True)
        res.write_csv(args.csv)
        print(f"wrote {args.csv}")
    if args.png:
        os.makedirs(os.path.dirname(args.png) or ".", exist_ok=True)
        try:
            draw(res, args.png)
        except CosimError as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
        print(f"wrote {args.png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
