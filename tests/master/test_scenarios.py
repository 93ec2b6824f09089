"""Every scenario in scenarios/ loads, its values are accepted by the FMUs, and it steps."""
from pathlib import Path

import numpy as np
import pytest

from ringfmu.master import cosim, scenario

SCENARIOS = sorted((Path(__file__).resolve().parents[2] / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_scenario_initializes_and_steps_through_fmi(fmu_dir, path):
    sc = scenario.load(path)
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
    sc = scenario.load(Path(__file__).resolve().parents[2] / "scenarios" / f"{name}.toml")
    units = ["CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics"]
    sc = sc.subsystem(units, step_deg=1.0)
    cols = cosim.run(sc, fmu_dir=fmu_dir, cycles=2, progress=False, trace_cycles=1)["columns"]
    reverse_deg = np.mean(cols["GasNetwork.mdot_gap1"] < 0) * 720.0
    assert (reverse_deg > 90.0) if reverse else (reverse_deg == 0.0), reverse_deg
