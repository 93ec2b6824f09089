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
