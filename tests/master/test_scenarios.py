"""Every scenario in scenarios/ loads, its values are accepted by the FMUs, and it runs."""
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from ringfmu.master import cosim
from ringfmu.system import scenario

from . import handover

SCENARIOS = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_initializes_and_steps_through_fmi(fmu_dir, path):
    sc = scenario.load(path, fmu_dir)
    master = cosim.Master(sc, fmu_dir)
    try:
        master.initialize()
        for _ in range(4):
            master.advance()
        values = np.array(list(master.state.latest.values()), dtype=float)
        assert np.all(np.isfinite(values))
        bore = sc.start_values["CrankKinematics"]["bore"]
        assert master.state.latest[("CrankKinematics", "V_cyl")] > np.pi / 4 * bore ** 2 * 1e-4
    finally:
        master.close()


@pytest.mark.parametrize("name, reverse", [("seed000_gas_engine_1600rpm", False),
                                           ("seed000_heavy_duty_diesel_1500rpm", True)])
def test_seed000_profiles_have_their_gas_flow_direction(fmu_dir, name, reverse):
    """Seed 000 §4.3: the gas engine's flow is always positive, the diesel's reverses."""
    sc = scenario.load(Path(__file__).resolve().parents[2] / "scenarios" / f"{name}.toml", fmu_dir)
    units = ["CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics"]
    sc = sc.subsystem(units, step_deg=1.0)
    cols = cosim.run(sc, fmu_dir=fmu_dir, cycles=2, progress=False, trace_cycles=1)["columns"]
    reverse_deg = np.mean(cols["GasNetwork.mdot_gap1"] < 0) * 720.0
    assert (reverse_deg > 90.0) if reverse else (reverse_deg == 0.0), reverse_deg


def _whole(sc, step_deg):
    slow = max(sc.slow_step_deg, step_deg)
    return replace(sc, step_deg=step_deg, slow_step_deg=step_deg * round(slow / step_deg))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_runs_a_whole_cycle_with_every_unit(fmu_dir, path):
    """One engine cycle at 2 deg with every unit the scenario declares; the land's oil
    account closes (held + released + LOC = supplied, to round-off), and so does the
    crown land's, whose supply is all the oil the other units send above the top ring."""
    sc = _whole(scenario.load(path, fmu_dir), 2.0)
    res = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False)
    last = res["cycles"][-1]
    assert np.isfinite(list(last.values())).all()
    if "OilTransport.m_balance@end" in last:
        assert abs(last["OilTransport.m_balance@end"]) < 1e-12
    if "CrownLand.m_balance@end" in last:
        assert abs(last["CrownLand.m_balance@end"]) < 1e-12
        if "FirstGroove" not in sc.units:  # else groove 1 gives some back (handover below)
            sent = last["RingLinerLubrication.m_loc_scraped@end"] + last["OilTransport.m_loc@end"]
            assert last["CrownLand.m_supplied@end"] == pytest.approx(sent, rel=1e-9, abs=1e-18)
    for unit in ("ThirdLand", "FirstGroove", "SecondGroove", "ThirdGroove"):  # oil passed on
        if f"{unit}.m_balance@end" in last:
            assert abs(last[f"{unit}.m_balance@end"]) < 1e-12, unit
    handed = handover.check(sc, res)
    if "ThirdLand" in sc.units:
        assert handed["ThirdLand"] > 0.0 and handed["OilTransport"] > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_runs_its_own_cycles_at_its_own_step(fmu_dir, path):
    sc = scenario.load(path, fmu_dir)
    res = cosim.run(sc, fmu_dir=fmu_dir, progress=False)
    assert len(res["cycles"]) == sc.cycles
