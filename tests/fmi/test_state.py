"""FMU state: get/step/set/step is bit-identical, serialisation round-trips, reset."""
import math

import pytest

from ringfmu.fmi.catalog import UNITS

from .host import Host

H = 1.0 / 12000.0  # 1 deg at 2000 rpm


def _drive(host, name, k):
    if name == "EngineCycle":
        host.set(theta=(k * 7.0) % 720.0)
    elif name == "GasNetwork":
        host.set(p_cyl=1e5 + 60e5 * math.exp(-((k - 35) / 8.0) ** 2))
    elif name == "RingLinerLubrication":  # the piston moves down from TDC and back up
        host.set(x_p=0.01 * math.sin(math.pi * (k + 1) / 60.0) ** 2,
                 v_p=0.01 * math.sin(2.0 * math.pi * (k + 1) / 60.0) * math.pi / 60.0 / H)
    elif name == "LinerVaporization":  # the piston goes down and the liner is exposed
        host.set(x_p=0.05 * math.sin(math.pi * k / 60.0) ** 2, p_cyl=2e5, T_gas=900.0,
                 ring_speed=50.0)
    elif name == "OilTransport":  # oil supplied, gas down the gap, then back up
        host.set(mdot_gap1=2e-4 if k < 40 else -1e-4, p_crown=30e5 if k < 40 else 4e5, p_land2=5e5,
                 mdot_gap2=5e-5, a_p=3000.0 * math.cos(k / 10.0), mdot_supply=1e-5, phi_supply=5.0)
    elif name == "ThirdLand":  # oil from the second ring and land, gas down the gaps, then up
        host.set(mdot_gap2=5e-5 if k < 40 else -3e-5, p_land2=3e5 if k < 40 else 0.5e5,
                 p_land3=1.5e5, mdot_gap3=3e-5, a_p=3000.0 * math.cos(k / 10.0),
                 mdot_supply=1e-5, mdot_supply_streak=6e-6, phi_supply=125.0, mdot_from_gap2=2e-6)
    elif name == "SecondGroove":  # oil from both lands, the ring crosses its groove and back,
        # gas out over each flank in turn
        host.set(mdot_from_land2=2e-6, mdot_from_land3=5e-7, a_p=8000.0 * math.cos(k / 10.0),
                 lift2=0.15e-3 * (1.0 - math.cos(k / 5.0)), mdot_upper2=-2e-5 if k < 40 else 1e-5,
                 mdot_lower2=1e-5 if k < 40 else -2e-5)
    elif name == "FirstGroove":  # the crown land's oil blown in, the top ring lifts and
        # lands, gas in over it, then out under it onto the second land
        host.set(mdot_from_land1=2e-6, a_p=8000.0 * math.cos(k / 10.0),
                 lift1=0.1e-3 * (1.0 - math.cos(k / 5.0)), mdot_upper1=1e-5 if k < 40 else -1e-5,
                 mdot_lower1=5e-6)
    elif name == "ThirdGroove":  # oil from the third land, the ring lifts and lands, gas
        # in over it, out under it and through the drain holes
        host.set(mdot_from_land3=2e-6, a_p=8000.0 * math.cos(k / 10.0),
                 lift3=0.15e-3 * (1.0 - math.cos(k / 5.0)), mdot_upper3=1e-5, mdot_lower3=5e-6,
                 mdot_drain=5e-6)
    elif name == "CrownLand":  # oil from the ring, the crevice fills then empties, TDC's fling
        host.set(mdot_up_scrape=2e-6, mdot_topland=3e-3 if k < 40 else -2e-3, p_crown=40e5,
                 a_p=8000.0 * math.cos(k / 10.0))
    elif name == "RingDynamics":  # the ring lifts and lands again within the window
        host.set(p_below1=3e5 if 32 <= k < 45 else 1e5, p_above1=1e5 + 1e4 * k)


@pytest.mark.parametrize("name", sorted(UNITS))
def test_get_step_set_step_is_bit_identical(fmu_dir, tmp_path, name):
    host = Host(fmu_dir / f"{name}.fmu", tmp_path).initialize()
    for k in range(30):
        _drive(host, name, k)
        host.fmu.doStep(k * H, H)
    state = host.fmu.getFMUstate()
    first = []
    for k in range(30, 60):
        _drive(host, name, k)
        host.fmu.doStep(k * H, H)
        first.append(host.outputs())
    host.fmu.setFMUstate(state)
    blob = host.fmu.serializeFMUstate(state)
    again = []
    for k in range(30, 60):
        _drive(host, name, k)
        host.fmu.doStep(k * H, H)
        again.append(host.outputs())
    assert again == first
    restored = host.fmu.deSerializeFMUstate(blob)
    host.fmu.setFMUstate(restored)
    _drive(host, name, 30)
    host.fmu.doStep(30 * H, H)
    assert host.outputs() == first[0]
    host.fmu.freeFMUstate(state)
    host.fmu.freeFMUstate(restored)
    host.close()


def test_reset_returns_to_the_state_right_after_instantiation(fmu_dir, tmp_path):
    host = Host(fmu_dir / "CrankKinematics.fmu", tmp_path)
    host.initialize(theta_start=100.0, omega=300.0)
    for k in range(10):
        host.fmu.doStep(k * H, H)
    host.fmu.reset()
    assert host.get("theta_start") == 0.0 and host.get("omega") == pytest.approx(209.43951, rel=1e-6)
    host.fmu.setupExperiment(startTime=0.0)
    host.initialize()
    fresh = Host(fmu_dir / "CrankKinematics.fmu", tmp_path).initialize()
    assert host.outputs() == fresh.outputs()
    host.close()
    fresh.close()


class _Exploit:
    """A pickle that, loaded, would create a file: what a crafted state file could do."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        return (open, (str(self.path), "w"))


def _errors(host):
    return " ".join(text for status, text in host.messages)


def test_a_crafted_state_that_would_run_code_is_refused_and_runs_nothing(fmu_dir, tmp_path):
    import pickle

    from fmpy.fmi1 import FMICallException

    host = Host(fmu_dir / "CrankKinematics.fmu", tmp_path).initialize()
    blob = host.fmu.serializeFMUstate(host.fmu.getFMUstate())
    target = tmp_path / "pwned"
    real = pickle.loads(bytes(blob))
    crafted = pickle.dumps({**real, "values": {**real["values"], "x": _Exploit(target)}})
    with pytest.raises(FMICallException):
        host.fmu.deSerializeFMUstate(crafted)
    assert not target.exists()
    assert "builtins.open" in _errors(host) or "io.open" in _errors(host)
    with pytest.raises(FMICallException):  # not a pickle at all
        host.fmu.deSerializeFMUstate(b"\x00garbage")
    assert "cannot be read" in _errors(host)
    host.close()


def test_a_state_of_another_unit_or_format_is_refused(fmu_dir, tmp_path):
    import pickle

    from fmpy.fmi1 import FMICallException

    crank = Host(fmu_dir / "CrankKinematics.fmu", tmp_path).initialize()
    cycle = Host(fmu_dir / "EngineCycle.fmu", tmp_path).initialize()
    other = cycle.fmu.getFMUstate()
    with pytest.raises(FMICallException):  # another unit's live handle
        crank.fmu.setFMUstate(other)
    assert "FMU state of EngineCycle" in _errors(crank) and "cannot be set on CrankKinematics" in _errors(crank)
    real = pickle.loads(bytes(crank.fmu.serializeFMUstate(crank.fmu.getFMUstate())))
    with pytest.raises(FMICallException):
        crank.fmu.deSerializeFMUstate(pickle.dumps({**real, "format": 99}))
    assert "format 99" in _errors(crank)
    crank.close()
    cycle.close()


def test_a_state_with_an_out_of_range_value_is_refused_naming_it(fmu_dir, tmp_path):
    import pickle

    from fmpy.fmi1 import FMICallException

    host = Host(fmu_dir / "CrankKinematics.fmu", tmp_path).initialize()
    real = pickle.loads(bytes(host.fmu.serializeFMUstate(host.fmu.getFMUstate())))
    bad = host.fmu.deSerializeFMUstate(pickle.dumps({**real, "values": {**real["values"], "bore": -1.0}}))
    with pytest.raises(FMICallException):
        host.fmu.setFMUstate(bad)
    assert "bore = -1 m is outside the valid range" in _errors(host)
    host.fmu.doStep(0.0, H)  # the instance is unharmed
    host.close()
