"""An FMU that ringfmu did not build (a pythonfmu peak-hold logger written here) placed
in a scenario: the master learns it from its modelDescription.xml and couples it, and
libcosim runs the same .ssp."""
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

from ringfmu.master import cosim, scenario as run_scenario, ssp
from ringfmu.system import scenario
from ringfmu.system.values import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
LOGGER = '''
from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class PeakHold(Fmi2Slave):
    """Running maximum of a coupled signal."""

    author = "ringfmu tests"
    description = "peak hold"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.u_max = 0.0
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("u_max", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        self.u_max = max(self.u_max, self.u)
        return True
'''


@pytest.fixture(scope="module")
def logged(tmp_path_factory, fmu_dir):
    from pythonfmu.builder import FmuBuilder

    folder = tmp_path_factory.mktemp("foreign")
    (folder / "peak_hold.py").write_text(LOGGER)
    fmu = FmuBuilder.build_FMU(folder / "peak_hold.py", dest=folder)
    path = folder / "logged.toml"
    path.write_text(f'''name = "cylinder pressure logged by a third-party FMU"
ring_pack = "{ROOT / 'scenarios' / 'isuzu_4jj1_2000rpm.toml'}"

[run]
step = "2 deg"

[system]
units = ["CrankKinematics", "EngineCycle", "PeakHold"]
fmus = {{ PeakHold = "{Path(fmu).name}" }}
connections = [["EngineCycle.p_cyl", "PeakHold.u"]]

[units.EngineCycle]
p_intake = "2.2 bar"
p_max_target = "145 bar"
''')
    return scenario.load(path, fmu_dir), folder


def test_a_foreign_fmu_runs_in_the_master(logged, fmu_dir):
    sc, _ = logged
    assert sc.units[-1] == "PeakHold" and ("EngineCycle", "p_cyl", "PeakHold", "u") in sc.connections
    cols = cosim.run(sc, fmu_dir=fmu_dir, cycles=1, progress=False)["columns"]
    # Gauss-Seidel: the logger steps after the cycle unit, on this step's pressure (the
    # pressure at t = 0, before any step, it never sees)
    np.testing.assert_allclose(cols["PeakHold.u_max"][1:],
                               np.maximum.accumulate(cols["EngineCycle.p_cyl"][1:]))
    assert cols["PeakHold.u_max"][-1] == pytest.approx(145e5, rel=1e-3)


def test_libcosim_runs_the_ssp_with_the_foreign_fmu(logged, fmu_dir, tmp_path):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    sc, _ = logged
    path = ssp.write_ssp(tmp_path / "logged.ssp", cosim.fmu_paths(fmu_dir, sc.units, sc.fmu_files),
                         sc.connections, [sc])
    assert ssp.validate(path) == []
    assert run_scenario.from_ssp(sc, path).units == sc.units
    zipfile.ZipFile(path).extractall(tmp_path / "logged")
    log_output_level(CosimLogLevel.ERROR)
    h = math.radians(sc.step_deg) / sc.speed
    ex = CosimExecution.from_ssp_file(ssp_path=str(tmp_path / "logged"), step_size=int(round(h * 1e9)))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    i = ex.slave_index_from_instance_name("PeakHold")
    vr = next(v.reference for v in ex.slave_variables(i) if v.name.decode() == "u_max")
    for _ in range(int(720 / sc.step_deg) + 1):  # Jacobi: the logger sees the pressure a step late
        assert ex.step()
    assert obs.last_real_values(i, [vr])[0] == pytest.approx(145e5, rel=1e-3)


def test_a_connection_to_a_port_the_fmu_lacks_is_named(logged, fmu_dir):
    _, folder = logged
    bad = folder / "bad.toml"
    bad.write_text((folder / "logged.toml").read_text().replace('"PeakHold.u"', '"PeakHold.y"'))
    with pytest.raises(ScenarioError, match=r"PeakHold.y is no input of PeakHold; valid: u"):
        scenario.load(bad, fmu_dir)
