"""The engine system model in ecos (ecospy, the Python API of the ecos co-simulation
engine): it loads the .ssp that ringfmu writes, applies the scenario's parameter sets by
their one name, steps it, and agrees with our master on the same step.  ecos exchanges
the connections after all units stepped (Jacobi) as libcosim does: the same tolerances
(tests/master/test_libcosim.py)."""
import math

import pytest

from ringfmu.master import cosim, scenario as run_scenario, ssp
from ringfmu.system import scenario

from .test_libcosim import ENGINE, TOLERANCE


def _ecos(path, name, h, steps, watch):
    import ecospy

    sim = ecospy.EcosSimulation(step_size=h, ssp_path=str(path))
    sim.init(parameter_set=name)  # one name selects every unit's set of the scenario
    series = {k: [] for k in watch}
    for _ in range(steps):
        sim.step()
        for unit, out in watch:
            series[(unit, out)].append(sim.get_real(f"{unit}::{out}"))
    sim.terminate()
    return series


@pytest.mark.slow
def test_ecos_runs_the_engine_system_ssp_and_agrees_with_our_master(fmu_dir, tmp_path):
    engine = scenario.load(ENGINE, fmu_dir)
    sc = engine.subsystem(engine.units, step_deg=2.0)
    path = ssp.write_ssp(tmp_path / "engine.ssp", {u: fmu_dir / f"{u}.fmu" for u in sc.units},
                         sc.connections, [sc])
    n = int(720 / sc.step_deg)
    theirs = _ecos(path, sc.path.stem, math.radians(sc.step_deg) / sc.speed, 2 * n, TOLERANCE)
    ours = cosim.run(run_scenario.from_ssp(sc, path), fmu_dir=fmu_dir, cycles=2, progress=False)
    for key, tol in TOLERANCE.items():
        mine = ours["columns"][".".join(key)][1:]
        second = theirs[key][n:]
        assert sum(second) / len(second) == pytest.approx(mine[n:].mean(), rel=tol), key
