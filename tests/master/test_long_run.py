"""Long-run master: save/resume, multi-rate slow units, periodic replay of the fast units."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from ringfmu.master import cosim
from ringfmu.system import scenario

from . import handover

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "isuzu_4jj1_2000rpm.toml"
UNITS = ["CrankKinematics", "EngineCycle", "GasNetwork", "OilTransport", "LinerVaporization"]


def _scenario(fmu_dir, **run):
    sc = scenario.load(DEFAULT, fmu_dir)
    starts = {u: dict(sc.start_values.get(u, {})) for u in UNITS}
    starts["OilTransport"].update(mdot_supply=2e-6, phi_supply=5.0, nx=240, ny=8)
    settings = dict(step_deg=2.0, slow_step_deg=2.0) | run
    return replace(sc, units=UNITS, start_values=starts, **settings)


def _last(result, name):
    return result["cycles"][-1][name]


def test_a_resumed_run_equals_the_uninterrupted_one(fmu_dir, tmp_path):
    sc = _scenario(fmu_dir)
    whole = cosim.run(sc, fmu_dir=fmu_dir, cycles=3, progress=False)
    saved = tmp_path / "run.pkl"
    cosim.run(sc, fmu_dir=fmu_dir, cycles=2, progress=False, save=saved)
    resumed = cosim.run(sc, fmu_dir=fmu_dir, cycles=3, progress=False, resume=saved)
    assert len(resumed["cycles"]) == 3
    assert resumed["cycles"] == whole["cycles"]
    for name, column in whole["columns"].items():
        np.testing.assert_array_equal(resumed["columns"][name], column, err_msg=name)


def test_a_run_resumed_while_replaying_equals_the_uninterrupted_one(fmu_dir, tmp_path):
    """Saved in the replay (its reference cycle with it), resumed, stepped on."""
    sc = _scenario(fmu_dir, replay=True, periodic_tol=5e-3, slow_step_deg=6.0)
    whole = cosim.run(sc, fmu_dir=fmu_dir, cycles=7, progress=False, trace_cycles=1)
    saved = tmp_path / "run.pkl"
    first = cosim.run(sc, fmu_dir=fmu_dir, cycles=5, progress=False, save=saved)
    assert first["events"] and first["events"][0][0] < 5  # saved while replaying
    resumed = cosim.run(sc, fmu_dir=fmu_dir, cycles=7, progress=False, resume=saved, trace_cycles=1)
    assert resumed["cycles"] == whole["cycles"]
    assert resumed["events"] == whole["events"]


def test_periodic_replay_gives_the_oil_of_full_stepping(fmu_dir):
    """Stated tolerance: oil on the land, released and evaporated within 0.5 %."""
    full = cosim.run(_scenario(fmu_dir), fmu_dir=fmu_dir, cycles=6, progress=False)
    fast = cosim.run(_scenario(fmu_dir, replay=True, periodic_tol=5e-3, check_every=2), fmu_dir=fmu_dir,
                     cycles=6, progress=False)
    assert any(text.startswith("replay") for _, text in fast["events"])
    for name in ("OilTransport.m_oil_land2@end", "OilTransport.m_released@end",
                 "LinerVaporization.m_vap@end"):
        assert _last(fast, name) == pytest.approx(_last(full, name), rel=5e-3), name
    assert _last(fast, "OilTransport.m_supplied@end") == pytest.approx(
        _last(full, "OilTransport.m_supplied@end"), rel=1e-12)


@pytest.mark.parametrize("slow, checked", [
    (("OilTransport", "LinerVaporization"), False),
    # the cylinder stepped slowly feeds the gas network: replay is checked
    (("EngineCycle", "OilTransport", "LinerVaporization"), True)])
def test_a_cycle_replayed_at_the_slow_step_equals_replay_step_by_step(fmu_dir, monkeypatch, slow,
                                                                      checked):
    """The slow units get the same inputs (the same means, summed in the same order),
    and the cycle means are summed alike: the same results to the bit."""
    sc = _scenario(fmu_dir, replay=True, periodic_tol=5e-3, check_every=3, slow_step_deg=6.0, slow_units=slow)
    whole = cosim.run(sc, fmu_dir=fmu_dir, cycles=8, progress=False, trace_cycles=1)
    monkeypatch.setattr(cosim.Master, "can_replay_cycle", lambda self: False)
    stepped = cosim.run(sc, fmu_dir=fmu_dir, cycles=8, progress=False, trace_cycles=1)
    assert whole["events"] == stepped["events"]
    texts = [text for _, text in whole["events"]]
    assert texts[0].startswith("replay")
    assert any(t.startswith("check") for t in texts) == checked
    assert ("no checks" in texts[0]) != checked
    assert whole["cycles"] == stepped["cycles"]
    for name, column in whole["columns"].items():
        np.testing.assert_array_equal(stepped["columns"][name], column, err_msg=name)


def test_slow_units_at_twice_the_step_keep_the_oil_and_the_vapour(fmu_dir):
    """Stated tolerance: 2 % on land oil and evaporated mass after 3 cycles."""
    base = cosim.run(_scenario(fmu_dir), fmu_dir=fmu_dir, cycles=3, progress=False)
    slow = cosim.run(_scenario(fmu_dir, slow_step_deg=4.0), fmu_dir=fmu_dir, cycles=3, progress=False)
    for name in ("OilTransport.m_oil_land2@end", "LinerVaporization.m_vap@end"):
        assert _last(slow, name) == pytest.approx(_last(base, name), rel=0.02), name


def test_halving_the_step_changes_blowby_per_cycle_by_under_one_percent(fmu_dir):
    units = ["CrankKinematics", "EngineCycle", "GasNetwork"]
    sc = scenario.load(DEFAULT, fmu_dir)
    sc = sc.subsystem(units)
    coarse = cosim.run(replace(sc, step_deg=1.0, slow_step_deg=1.0), fmu_dir=fmu_dir, cycles=2,
                       progress=False)
    fine = cosim.run(replace(sc, step_deg=0.5, slow_step_deg=0.5), fmu_dir=fmu_dir, cycles=2,
                     progress=False)
    assert _last(coarse, "GasNetwork.blowby") == pytest.approx(_last(fine, "GasNetwork.blowby"), rel=0.01)


def test_cycle_table_gives_loc_per_indicated_kwh():
    """17.68 bar IMEP in 0.75 L at 2000 rpm is 22.1 kW per cylinder; 1 g/h is 0.045 g/kWh."""
    from ringfmu.master import results
    from ringfmu.system.wiring import REPORT

    rows = [{"EngineCycle.imep@end": 17.68e5, "LinerVaporization.mdot_vap": 1e-3 / 3600,
             "OilTransport.mdot_loc_gap1": 0.0, "OilTransport.m_oil_land2@end": 2e-6}]
    table = results.cycle_table({"cycles": rows}, 0.75e-3, 2000 * np.pi / 30, REPORT)
    power_kw = 17.68e5 * 0.75e-3 * (2000 / 60 / 2) / 1e3
    assert table["LOC_vaporization [g/kWh]"][0] == pytest.approx(1.0 / power_kw, rel=1e-12)
    assert table["LOC_total [g/h]"][0] == pytest.approx(1.0)
    assert table["oil_land2 [mg]"][0] == pytest.approx(2.0)


def test_fixed_point_iteration_converges_the_gas_ring_loop(fmu_dir):
    """Ring lifts and twists fed back to the gas network agree to 1e-8 of their range in
    almost every step of a cycle at the default 0.5 deg (steps where a ring changes its
    seat, a discontinuous map, may not converge and are counted), and the consistent
    coupling gives the blow-by of the explicit one at the same step to its one-step-lag
    error (a few per cent; halving the explicit step moves it by 0.5 %)."""
    units = ["CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics"]
    sc = scenario.load(DEFAULT, fmu_dir)
    sc = sc.subsystem(units, step_deg=0.5, iterations=12, iteration_tol=1e-8)
    res = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False)
    assert res["unconverged_steps"] < 0.01 * 1440  # of 1440 steps
    assert res["iterations_used"] > 2  # the loop did need iterating
    explicit = cosim.run(replace(sc, iterations=1), fmu_dir=fmu_dir, cycles=1, progress=False)
    assert res["cycles"][-1]["GasNetwork.blowby"] == pytest.approx(
        explicit["cycles"][-1]["GasNetwork.blowby"], rel=0.05)


def test_a_subsystem_driven_by_a_recorded_cycle_equals_the_full_run(fmu_dir):
    """The gas network and vaporization stepped alone on a recorded cycle of the crank and
    cylinder units receive exactly what those units handed on in the full run."""
    sc = _scenario(fmu_dir).subsystem(["CrankKinematics", "EngineCycle", "GasNetwork", "LinerVaporization"])
    full = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False,
                     record=("CrankKinematics", "EngineCycle"))
    driven = cosim.run(sc.subsystem(["GasNetwork", "LinerVaporization"]), fmu_dir=fmu_dir, cycles=1,
                       progress=False, driver=full["recording"])
    for key in ("GasNetwork.blowby", "GasNetwork.p_land2", "LinerVaporization.mdot_vap",
                "EngineCycle.p_cyl"):
        assert driven["cycles"][0][key] == pytest.approx(full["cycles"][0][key], rel=1e-12), key
    with pytest.raises(ValueError, match="recorded at 2 deg"):
        cosim.Master(sc.subsystem(["GasNetwork"], step_deg=1.0), fmu_dir, driver=full["recording"])


@pytest.mark.slow
@pytest.mark.parametrize("name", ["isuzu_4jj1_2000rpm", "seed004_gasoline_2000rpm_low"])
def test_every_oil_account_closes_to_1e9_over_1000_cycles(fmu_dir, name):
    """Issue 24: the oil on the liner, the lands, the crown land and the evaporated oil,
    each unit's account (held + passed on - supplied), drifts by under 1e-9 of the oil
    through it from its first cycle to its 1000th, as a user runs the scenario (slow
    units at 10 deg, the fast units replayed); with the third land (seed 004, throttled)
    the oil the two lands pass each other through the second ring gap and groove 2 is
    what the other received, but for one slow step's flow on its way."""
    sc = scenario.load(DEFAULT.parent / f"{name}.toml", fmu_dir)
    if "ThirdLand" in sc.units:  # two coarse lands (a balance holds on any grid), replayed
        starts = {u: dict(v) for u, v in sc.start_values.items()}  # fast units as in the default
        for land in ("OilTransport", "ThirdLand"):
            starts[land].update(nx=240, ny=8)
        sc = replace(sc, start_values=starts, replay=True)
    res = cosim.run(sc, fmu_dir=fmu_dir, cycles=1000, progress=False, trace_cycles=1)
    first, last = res["cycles"][0], res["cycles"][-1]
    accounts = [("RingLinerLubrication", "m_supplied"), ("OilTransport", "m_supplied"),
                ("CrownLand", "m_supplied"), ("LinerVaporization", "m_vap")]
    accounts += [(u, "m_supplied") for u in ("ThirdLand", "FirstGroove", "SecondGroove",
                                             "ThirdGroove") if u in sc.units]
    for unit, through in accounts:
        drift = last[f"{unit}.m_balance@end"] - first[f"{unit}.m_balance@end"]
        assert abs(drift) < 1e-9 * max(abs(last[f"{unit}.{through}@end"]), 1e-12), unit
    assert last["CrownLand.m_supplied@end"] > 0.0
    if "ThirdLand" not in sc.units:
        return
    handover.check(sc, res)
    assert last["ThirdLand.m_up@end"] + last["ThirdLand.m_up_groove2@end"] > 0.0
