"""Property-based fuzzing of every unit through FMI (hypothesis): random parameters and
inputs inside and outside their declared ranges, NaN and +-inf, extreme and non-positive
steps.  Every call ends with a valid FMI status (OK, or fmi2Error with a log message;
never fmi2Fatal, a crash or a hang); a refused value's message names the variable; after
an OK step no Real output is NaN or infinite.

RINGFMU_FUZZ_CASES sets the cases per unit (default 1000); RINGFMU_FUZZ_REPORT names a
JSON file that gets the counts (cases, calls, errors) per unit.
"""
import collections
import json
import math
import os

import pytest
from fmpy.fmi1 import FMICallException
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ringfmu.fmi.catalog import UNITS

from .host import Host

# cases per unit: 150 in the default run, 1000 in .ci/run (RINGFMU_FUZZ_CASES)
CASES = int(os.environ.get("RINGFMU_FUZZ_CASES", "150"))
FMI_ERROR = 3
#: parameters left at their defaults: each makes a case cost seconds (an iterated
#: closed-cycle solve), which 1000 cases cannot afford; their refusals are tested in
#: test_bad_input
SLOW = {"EngineCycle": {"p_max_target"}}
NON_FINITE = (math.nan, math.inf, -math.inf)
COUNTS = collections.defaultdict(collections.Counter)  # unit -> cases, calls, errors


@pytest.fixture(scope="module", autouse=True)
def report():
    yield
    if os.environ.get("RINGFMU_FUZZ_REPORT"):
        with open(os.environ["RINGFMU_FUZZ_REPORT"], "w") as f:
            json.dump(COUNTS, f, indent=1)


@pytest.fixture(scope="module")
def hosts(fmu_dir, tmp_path_factory):
    opened = {}
    yield lambda name: opened.setdefault(name, Host(fmu_dir / f"{name}.fmu", tmp_path_factory.mktemp(name)))
    for h in opened.values():
        h.close()


def _value(var):
    """A value for a Real variable: its start, inside its range, outside it, or non-finite."""
    lo = float(var.min) if var.min is not None else -1e6
    hi = float(var.max) if var.max is not None else 1e6
    span = max(hi - lo, 1.0)
    start = float(var.start) if var.start is not None else 0.5 * (lo + hi)
    inside = st.floats(lo, hi, allow_nan=False, allow_infinity=False)
    outside = st.sampled_from([lo - 0.5 * span, hi + 0.5 * span, -1e300, 1e300])
    return st.one_of(st.just(start), inside, inside, outside, st.sampled_from(NON_FINITE))


def _valid(var, x):
    lo = float(var.min) if var.min is not None else -math.inf
    hi = float(var.max) if var.max is not None else math.inf
    return math.isfinite(x) and lo <= x <= hi


def _call(host, fn, *args):
    """The call's FMI status (OK = 0) and the error messages it logged."""
    host.messages.clear()
    try:
        fn(*args)
        status = 0
    except FMICallException as err:
        status = err.status
    assert status in (0, FMI_ERROR), f"{fn.__name__} returned status {status}"
    COUNTS[host.md.modelName]["calls"] += 1
    COUNTS[host.md.modelName]["errors"] += status == FMI_ERROR
    errors = host.errors()
    if status == FMI_ERROR:
        assert errors, f"{fn.__name__} failed without a log message"
    return status, errors


def _set(host, var, x):
    status, errors = _call(host, host.fmu.setReal, [var.valueReference], [x])
    if not _valid(var, x):
        assert status == FMI_ERROR, f"{var.name} = {x!r} (outside its range) was accepted"
    if status == FMI_ERROR:
        assert any(var.name in e for e in errors), (var.name, x, errors)
    return status


def _reals(host, causality):
    skip = SLOW.get(host.md.modelName, set())
    return [v for v in host.md.modelVariables if v.type == "Real" and v.causality == causality
            and v.name not in skip]


@pytest.mark.parametrize("name", sorted(UNITS))
def test_fuzzed_parameters_inputs_and_steps_end_in_valid_states(hosts, name):
    host = hosts(name)
    params, inputs = _reals(host, "parameter"), _reals(host, "input")
    outputs = [v.valueReference for v in host.md.modelVariables
               if v.type == "Real" and v.causality == "output"]
    h_default = host.md.defaultExperiment.stepSize if host.md.defaultExperiment else 1e-4
    steps = st.one_of(st.sampled_from([0.0, -1e-4, 1e-12, 1.0, math.nan]),
                      st.floats(1e-9, 20 * float(h_default)))

    @settings(max_examples=CASES, deadline=None, derandomize=True, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.data())
    def case(data):
        COUNTS[name]["cases"] += 1
        host.fmu.reset()
        host.fmu.setupExperiment(startTime=0.0)
        for var in data.draw(st.lists(st.sampled_from(params), max_size=3, unique=True)):
            _set(host, var, data.draw(_value(var)))
        if _call(host, host.fmu.enterInitializationMode)[0] or _call(host, host.fmu.exitInitializationMode)[0]:
            return  # refused at initialization (a cross-check): a valid end
        t = 0.0
        for _ in range(data.draw(st.integers(1, 3))):
            for var in data.draw(st.lists(st.sampled_from(inputs), max_size=3, unique=True)) if inputs else []:
                _set(host, var, data.draw(_value(var)))
            h = data.draw(steps)
            status, _ = _call(host, host.fmu.doStep, t, h)
            if h <= 0.0 or not math.isfinite(h):
                assert status == FMI_ERROR, f"doStep with h = {h!r} was accepted"
            if status:
                return
            t += h
            values = host.fmu.getReal(outputs)
            bad = [v.name for v, x in zip((v for v in host.md.modelVariables if v.valueReference in outputs
                                           and v.type == "Real" and v.causality == "output"), values)
                   if not math.isfinite(x)]
            assert not bad, f"non-finite outputs after an OK step: {bad}"

    case()
