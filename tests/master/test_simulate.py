"""`ringfmu simulate` on the default scenario, cross-checked against in-process physics."""
from pathlib import Path

import numpy as np
import pytest

from ringfmu.cli import main
from ringfmu.units import to_si
from ringfmu.master import results
from ringfmu.system import scenario
from ringfmu.physics import engine_cycle as ec
from ringfmu.physics import kinematics as k

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "isuzu_4jj1_2000rpm.toml"


@pytest.fixture(scope="module")
def run(fmu_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    assert main(["--dest", str(fmu_dir), "simulate", str(DEFAULT), "--cycles", "1",
                 "--out", str(out), "--quiet"]) == 0
    return out


def test_writes_results_with_units_and_a_plot(run):
    cols, units = results.read_csv(run / "timeseries.csv")
    assert units["EngineCycle.p_cyl"] == "Pa" and units["CrankKinematics.x_p"] == "m"
    assert len(cols["time"]) == 1441  # one cycle at 0.5 deg, both ends
    assert (run / "cycle.png").stat().st_size > 10_000
    assert (run / "loc.png").stat().st_size > 10_000
    assert sorted(p.name for p in run.iterdir()) == ["cycle.png", "cycles.csv", "loc.png",
                                                      "timeseries.csv"]


def test_master_through_fmi_equals_the_physics_in_process(run, fmu_dir):
    cols, _ = results.read_csv(run / "timeseries.csv")
    sc = scenario.load(DEFAULT, fmu_dir)
    crank = sc.start_values["CrankKinematics"]
    geom = k.CrankGeometry(crank["bore"], crank["stroke"], crank["rod_length"],
                           crank["pin_offset"], crank["compression_ratio"])
    theta = np.degrees(sc.speed * cols["time"])
    np.testing.assert_allclose(np.unwrap(cols["CrankKinematics.theta"], period=720), theta, atol=1e-8)
    x, v, a, _ = k.piston_motion(geom, np.radians(theta), sc.speed)
    np.testing.assert_allclose(cols["CrankKinematics.v_p"], v, atol=1e-10)
    ecs = sc.start_values["EngineCycle"]
    s = ec.WiebeSettings(speed=sc.speed, p_intake=ecs["p_intake"], T_intake=ecs["T_intake"],
                         p_exhaust=ecs["p_exhaust"], theta_ivc=ecs["theta_ivc"],
                         theta_evo=ecs["theta_evo"], theta_soc=ecs["theta_soc"],
                         duration=ecs["burn_duration"], T_wall=ecs["T_wall"])
    q = ec.heat_for_peak_pressure(geom, s, ecs["p_max_target"])
    table = ec.wiebe_cycle(geom, s, q)
    p = [table.state(t % 720.0)[0] for t in theta]
    np.testing.assert_allclose(cols["EngineCycle.p_cyl"], p, rtol=1e-9)


def test_default_scenario_hits_its_published_operating_point(run):
    cols, _ = results.read_csv(run / "timeseries.csv")
    assert cols["EngineCycle.p_max"][-1] == pytest.approx(to_si("145 bar", "Pa"), rel=1e-6)
    # 408 Nm from 2999 cc is a BMEP of 17.1 bar; indicated must exceed it by the friction
    bmep = 4 * np.pi * 408.0 / 2.999e-3
    assert 1.0 < cols["EngineCycle.imep"][-1] / bmep < 1.15


def test_gas_network_through_fmi_equals_the_physics_in_process(run, fmu_dir):
    """Step the physics with the cylinder pressure and ring positions the master fed the
    FMU (ring positions of the step before: Gauss-Seidel order): same pressures."""
    from ringfmu.fmi.slaves.gas_network import GasNetwork
    from ringfmu.physics import gas_network as gn

    cols, _ = results.read_csv(run / "timeseries.csv")
    sc = scenario.load(DEFAULT, fmu_dir)
    slave = GasNetwork(instance_name="ref", resources=".")  # the scenario's pack, in-process
    for key, value in sc.start_values["GasNetwork"].items():
        setattr(slave, key, value)
    slave.setup_experiment(0.0)
    slave.enter_initialization_mode()
    slave.exit_initialization_mode()
    net, state = slave.net, slave.state
    t_land = np.array([slave.T_land1, slave.T_land2, slave.T_land3])
    p_cyl, T_cyl = cols["EngineCycle.p_cyl"], cols["EngineCycle.T_gas"]
    land2 = [net.pressures(state.m, t_land)[2]]
    lift = np.column_stack([cols[f"RingDynamics.lift{j}"] for j in (1, 2, 3)])
    twist = np.column_stack([cols[f"RingDynamics.twist{j}"] for j in (1, 2, 3)])
    for i in range(1, len(p_cyl)):
        bc = gn.Boundary(p_cyl[i - 1], p_cyl[i], T_cyl[i], 1e5, t_land, lift[i - 1], twist[i - 1])
        state = net.step(state, np.radians(sc.step_deg) / sc.speed, bc)  # the master's exact h
        land2.append(net.state_pressures(state, t_land, lift[i - 1])[2])
    # 1e-7, a tenth of the integrator's rtol: an adaptive substep decision may flip at
    # rounding level between the two runs
    np.testing.assert_allclose(cols["GasNetwork.p_land2"], land2, rtol=1e-7)
