"""The whole system through FMI equals the same loop over the units in-process."""
from dataclasses import replace
from pathlib import Path

import numpy as np

from ringfmu.master import cosim
from ringfmu.system import scenario

from .in_process import open_in_process

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "isuzu_4jj1_2000rpm.toml"


def test_every_output_of_the_full_system_through_fmi_equals_the_in_process_loop(fmu_dir):
    """One cycle at 4 deg of all seven units, same coupling order: identical to 1e-12."""
    sc = replace(scenario.load(DEFAULT, fmu_dir), step_deg=4.0, slow_step_deg=4.0)
    sc.start_values["RingLinerLubrication"] = dict(sc.start_values.get("RingLinerLubrication", {}),
                                                   n_liner_nodes=200)
    fmi = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False)
    ref = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False, opener=open_in_process)
    assert set(fmi["columns"]) == set(ref["columns"])
    for name, column in ref["columns"].items():
        scale = max(np.abs(column).max(), 1e-30)
        np.testing.assert_allclose(fmi["columns"][name], column, rtol=1e-12, atol=1e-12 * scale,
                                   err_msg=name)
