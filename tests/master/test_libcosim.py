"""The engine system model in a third-party co-simulation engine: libcosim (Open
Simulation Platform) loads the .ssp that ringfmu writes, applies its parameter sets,
steps it, and agrees with our master on the same step.

libcosim's fixed-step algorithm exchanges every connection after all units stepped
(Jacobi), ours in coupling order (Gauss-Seidel): the second cycles agree to the
tolerances below at 2 deg, blow-by least (it follows the ring lift, which either scheme
hands to the gas network one step late, the Jacobi one also the pressures).
"""
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

from ringfmu.master import cosim, scenario as run_scenario, ssp
from ringfmu.system import scenario

ENGINE = Path(__file__).resolve().parents[2] / "scenarios" / "engine_system_isuzu.toml"
#: output -> relative tolerance of the second cycle's mean
TOLERANCE = {("Crankshaft", "omega"): 1e-3, ("Crankshaft", "T_fric"): 0.03,
             ("RingLinerLubrication", "P_fric1"): 0.03, ("GasNetwork", "p_land2"): 0.02,
             ("RingDynamics", "F_radial1"): 0.02, ("GasNetwork", "blowby"): 0.2}


def _libcosim(folder, h, steps, watch):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp_path=str(folder), step_size=int(round(h * 1e9)))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    refs = {}
    for unit, out in watch:
        i = ex.slave_index_from_instance_name(unit)
        refs[(unit, out)] = (i, next(v.reference for v in ex.slave_variables(i) if v.name.decode() == out))
    series = {k: [] for k in watch}
    for _ in range(steps):
        assert ex.step()
        for k, (i, vr) in refs.items():
            series[k].append(obs.last_real_values(i, [vr])[0])
    return {k: np.array(v) for k, v in series.items()}


def test_libcosim_runs_the_engine_system_ssp_and_agrees_with_our_master(fmu_dir, tmp_path):
    engine = scenario.load(ENGINE, fmu_dir)
    sc = engine.subsystem(engine.units, step_deg=2.0)
    path = ssp.write_ssp(tmp_path / "engine.ssp", {u: fmu_dir / f"{u}.fmu" for u in sc.units},
                         sc.connections, [sc])
    zipfile.ZipFile(path).extractall(tmp_path / "engine")
    n = int(720 / sc.step_deg)
    theirs = _libcosim(tmp_path / "engine", math.radians(sc.step_deg) / sc.speed, 2 * n, TOLERANCE)
    ours = cosim.run(run_scenario.from_ssp(sc, path), fmu_dir=fmu_dir, cycles=2, progress=False)
    for key, tol in TOLERANCE.items():
        mine = ours["columns"][".".join(key)][1:]
        assert theirs[key][n:].mean() == pytest.approx(mine[n:].mean(), rel=tol), key
    # the crank's energy account closes in the coupled run: gas - friction - load = kinetic
    end = ours["cycles"][-1]
    work = end["Crankshaft.W_gas@end"] - end["Crankshaft.W_fric@end"] - end["Crankshaft.W_load@end"]
    e0 = 0.5 * sc.start_values["Crankshaft"]["inertia"] * sc.start_values["Crankshaft"]["omega_ref"] ** 2
    assert end["Crankshaft.E_kin@end"] - e0 == pytest.approx(work, abs=1e-9 * e0)
    assert end["Crankshaft.W_fric@end"] > 0.0  # the ring friction brakes the crank


_STEP_ONCE = """
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
print("stepped", CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=100000).step(), flush=True)
"""


@pytest.mark.parametrize("mode", ["wiebe", "trace"])
def test_a_string_parameter_without_a_connector_reaches_the_unit(fmu_dir, tmp_path, mode):
    """String variables are no SSD connectors (OMSimulator refuses them); libcosim still
    applies their values from the parameter set: EngineCycle in mode 'trace' without a
    trace file refuses to start with its message (libcosim then aborts, in a child
    process here), in mode 'wiebe' it steps."""
    import subprocess
    import sys
    from dataclasses import replace

    sc = scenario.load(ENGINE.with_name("isuzu_4jj1_2000rpm.toml"), fmu_dir)
    sc = sc.subsystem(["CrankKinematics", "EngineCycle"], step_deg=2.0)
    starts = {u: dict(v) for u, v in sc.start_values.items()}
    starts["EngineCycle"]["mode"] = mode
    sc = replace(sc, start_values=starts)
    path = ssp.write_ssp(tmp_path / "cycle.ssp", {u: fmu_dir / f"{u}.fmu" for u in sc.units},
                         sc.connections, [sc])
    zipfile.ZipFile(path).extractall(tmp_path / "cycle")
    run = subprocess.run([sys.executable, "-c", _STEP_ONCE, str(tmp_path / "cycle")],
                         capture_output=True, text=True, timeout=300)
    refused = "trace_file = '' is empty" in run.stdout + run.stderr
    assert refused is (mode == "trace")
    assert ("stepped True" in run.stdout) is (mode == "wiebe")
