"""Gas network over a diesel cycle: mass balance, step convergence, reverse flow."""
import numpy as np
import pytest

from ringfmu.physics import engine_cycle as ec
from ringfmu.physics import gas_network as gn
from ringfmu.physics import kinematics as k

GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
OMEGA = 2000 * np.pi / 30
PACK = gn.PackGeometry(
    bore=0.0954, land_height=(12e-3, 6e-3, 5e-3), land_clearance=(0.35e-3, 0.30e-3, 0.25e-3),
    chamfer=(0.3e-3,) * 3,
    rings=(gn.Ring(2.5e-3, 3.4e-3, 0.2e-3, 4e-3, 0.45e-3, 0.35e-3),
           gn.Ring(2.0e-3, 3.4e-3, 0.3e-3, 4e-3, 0.70e-3, 0.20e-3),
           gn.Ring(3.0e-3, 2.4e-3, 0.3e-3, 3e-3, 0.50e-3, 0.25e-3)))
T_LAND = np.array([520.0, 460.0, 430.0])


@pytest.fixture(scope="module")
def cycle():
    s = ec.WiebeSettings(speed=OMEGA, p_intake=2.2e5, T_intake=330.0, p_exhaust=2.4e5,
                         theta_soc=352.0, duration=55.0)
    return ec.wiebe_cycle(GEOM, s, ec.heat_for_peak_pressure(GEOM, s, 145e5))


def run(cycle, step_deg, cycles=2):
    net = gn.GasNetwork(PACK)
    state = gn.NetworkState(1e5 * net.V / (gn.R_GAS * net.temperatures(T_LAND)))
    H = np.radians(step_deg) / OMEGA
    p_prev = cycle.state(0.0)[0]
    n = int(round(720 / step_deg))
    rows = []
    for i in range(cycles * n):
        theta = (i + 1) * step_deg
        p, T = cycle.state(theta % 720)[:2]
        bc = gn.Boundary(p_prev, p, T, 1e5, T_LAND, np.zeros(3), np.zeros(3))
        state = net.step(state, H, bc)
        p_prev = p
        rows.append((theta % 720, *net.pressures(state.m, T_LAND), *net.flows(state.m, bc),
                     state.m.sum(), state.m_from_cyl, state.m_to_cc))
    return np.array(rows)


@pytest.fixture(scope="module")
def half_deg(cycle):
    return run(cycle, 0.5)


def test_gas_mass_is_conserved_over_a_cycle(half_deg):
    last = half_deg[-1441:]
    m_net, m_in, m_out = last[:, -3], last[:, -2], last[:, -1]
    change = m_net[-1] - m_net[0]
    through = (m_in[-1] - m_in[0]) - (m_out[-1] - m_out[0])
    throughput = m_out[-1] - m_out[0]
    assert abs(change - through) <= 1e-9 * throughput
    assert throughput > 0


def test_second_land_peaks_below_and_after_the_cylinder(half_deg, cycle):
    last = half_deg[-1440:]
    theta, land2 = last[:, 0], last[:, 3]
    assert 0.03 * cycle.p_max < land2.max() < 0.4 * cycle.p_max
    assert theta[np.argmax(land2)] > cycle.theta_pmax + 20.0
    # late in expansion the second land is above the crown: reverse flow in the top ring gap
    gap1 = last[:, 1 + 6 + 3]
    late = (theta > 500) & (theta < 700)
    assert np.any(gap1[late] < 0) and np.all(gap1[(theta > 340) & (theta < 400)] > 0)


def test_land_pressures_converge_as_the_step_shrinks(cycle):
    ref = run(cycle, 0.25)
    errors = []
    for step in (2.0, 1.0, 0.5):
        r = run(cycle, step)
        every = int(round(2.0 / step))
        rr = r[-int(720 / step):][every - 1::every]
        fine = ref[-2880:][int(round(2.0 / 0.25)) - 1::int(round(2.0 / 0.25))]
        errors.append(np.max(np.abs(rr[:, 3] - fine[:, 3])) / fine[:, 3].max())
    assert errors[0] < 2e-3 and errors[-1] < errors[0]
    assert errors[-1] < 5e-4


def test_flank_gaps_follow_lift_and_twist():
    upper, lower = gn.flank_gaps(PACK, [0.0, 0.1e-3, 0.3e-3], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(upper, [0.2e-3, 0.2e-3, 0.0], atol=1e-15)
    np.testing.assert_allclose(lower, [0.0, 0.1e-3, 0.3e-3], atol=1e-15)
    upper, lower = gn.flank_gaps(PACK, [0.05e-3, 0, 0], [0.01, 0, 0])  # 0.01 rad over 3.4 mm
    assert upper[0] == pytest.approx(0.2e-3 - 0.05e-3 - 0.017e-3)
    assert lower[0] == pytest.approx(0.05e-3 - 0.017e-3)


def test_hot_end_gap_closes_with_ring_and_opens_with_bore_temperature():
    cool = gn.PackGeometry(**{**PACK.__dict__, "T_liner": PACK.T_ref})
    assert gn.hot_end_gap(cool, [PACK.T_ref] * 3) == pytest.approx([r.end_gap for r in PACK.rings])
    warm_piston = gn.hot_end_gap(cool, [520.0] * 3)
    # ring at (520 + T_ref) / 2, bore at T_ref: pi B alpha_ring dT
    assert PACK.rings[0].end_gap - warm_piston[0] == pytest.approx(
        np.pi * 0.0954 * 11.5e-6 * (520 - 293.15) / 2, rel=1e-12)
    warm_bore = gn.hot_end_gap(PACK, [2 * PACK.T_liner - PACK.T_ref] * 3)  # ring at T_liner too
    assert np.all(warm_bore > gn.hot_end_gap(PACK, [2 * PACK.T_liner] * 3))
    assert np.all(gn.hot_end_gap(PACK, T_LAND) > 0)


def test_non_physical_groove_is_reported():
    bad = gn.PackGeometry(**{**PACK.__dict__, "rings": (
        gn.Ring(2.5e-3, 5e-3, 0.2e-3, 4e-3, 0.45e-3, 0.35e-3), *PACK.rings[1:])})
    problems = gn.check_pack(bad)
    assert any("groove_depth1" in p for p in problems)
    assert gn.check_pack(PACK) == []


def run_energy(cycle, factor=1.0, step_deg=1.0, cycles=2):
    pack = gn.PackGeometry(**{**PACK.__dict__, "heat_transfer_factor": factor})
    net = gn.GasNetwork(pack, energy=True)
    state = net.initial_state(1e5, T_LAND)
    H = np.radians(step_deg) / OMEGA
    p_prev = cycle.state(0.0)[0]
    rows, states = [], [state]
    for i in range(int(cycles * 720 / step_deg)):
        theta = (i + 1) * step_deg
        p, T = cycle.state(theta % 720)[:2]
        bc = gn.Boundary(p_prev, p, T, 1e5, T_LAND, np.zeros(3), np.zeros(3))
        state = net.step(state, H, bc)
        states.append(state)
        p_prev = p
        rows.append(net.state_pressures(state, T_LAND))
    return np.array(rows), states, net


def test_energy_option_conserves_mass_and_energy(cycle):
    _, states, net = run_energy(cycle, cycles=1)
    a, b = states[0], states[-1]
    dU = b.U.sum() - a.U.sum()
    flux = (b.e_from_cyl - a.e_from_cyl) - (b.e_to_cc - a.e_to_cc) - (b.q_wall - a.q_wall)
    assert abs(dU - flux) <= 1e-9 * (b.e_to_cc - a.e_to_cc)
    dm = b.m.sum() - a.m.sum()
    assert abs(dm - ((b.m_from_cyl - a.m_from_cyl) - (b.m_to_cc - a.m_to_cc))) <= 1e-9 * b.m_to_cc


def test_energy_option_tends_to_isothermal_with_strong_wall_heat_transfer(cycle):
    iso = run(cycle, 1.0)[-720:, 1:7]
    err = [np.max(np.abs(run_energy(cycle, factor=f)[0][-720:, 2] - iso[:, 2])) / iso[:, 2].max()
           for f in (1.0, 1e2, 1e4)]
    assert err[2] < 1e-3  # converges to isothermal ...
    assert err[0] > err[1] > err[2]  # ... monotonically, and finite heat transfer matters


@pytest.mark.parametrize("rpm, step_deg", [(600, 2.0), (3000, 0.1)])
def test_stable_over_the_range_of_speeds_and_steps(cycle, rpm, step_deg):
    """Communication steps of 0.1-2 deg at 600-3000 rpm: positive, finite, mass balanced."""
    net = gn.GasNetwork(PACK)
    state = net.initial_state(1e5, T_LAND)
    omega = rpm * np.pi / 30
    H = np.radians(step_deg) / omega
    p_prev = cycle.state(0.0)[0]
    start = state
    peak = 0.0
    for i in range(int(round(720 / step_deg))):
        p, T = cycle.state(((i + 1) * step_deg) % 720)[:2]
        state = net.step(state, H, gn.Boundary(p_prev, p, T, 1e5, T_LAND, np.zeros(3), np.zeros(3)))
        p_prev = p
        pressures = net.state_pressures(state, T_LAND)
        assert np.all(np.isfinite(pressures)) and np.all(pressures > 0.5e5)
        peak = max(peak, pressures[2])
    balance = (state.m.sum() - start.m.sum()) - (state.m_from_cyl - state.m_to_cc)
    assert abs(balance) <= 1e-9 * state.m_to_cc
    assert 1.5e5 < peak < cycle.p_max


def test_ring_lift_moves_volume_between_the_lands_and_opens_the_lower_flank(cycle):
    V0 = gn.vessel_volumes(PACK)
    V1 = gn.vessel_volumes(PACK, lift=(0.1e-3, 0.3e-3, 0.0))
    flank = [np.pi * gn.ring_diameter(PACK, j) * PACK.rings[j].width for j in range(3)]
    assert V1.sum() == pytest.approx(V0.sum(), rel=1e-14)  # rings 1 and 2 only shift gas space
    assert V0[0] - V1[0] == pytest.approx(flank[0] * 0.1e-3, rel=1e-12)
    assert V1[4] - V0[4] == pytest.approx(flank[1] * 0.3e-3, rel=1e-12)
    np.testing.assert_array_equal(V0[[1, 3, 5]], V1[[1, 3, 5]])
    # a top ring floating mid-groove opens a path over and under it: a higher second land;
    # held on its upper flank it seals there and the second land sees about the seated case
    net = gn.GasNetwork(PACK)
    peaks = []
    for lift1 in (0.0, 0.1e-3, 0.2e-3):
        lift = np.array([lift1, 0.0, 0.0])
        state, p_prev, peak = net.initial_state(1e5, T_LAND, lift), cycle.state(0.0)[0], 0.0
        for i in range(720):
            p, T = cycle.state(i + 1.0)[:2]
            bc = gn.Boundary(p_prev, p, T, 1e5, T_LAND, lift, np.zeros(3))
            state, p_prev = net.step(state, np.radians(1.0) / OMEGA, bc), p
            peak = max(peak, net.state_pressures(state, T_LAND, lift)[2])
        peaks.append(peak)
    assert peaks[1] > 1.5 * peaks[0]
    assert peaks[2] == pytest.approx(peaks[0], rel=0.05)


def test_compiled_integrator_takes_the_steps_of_the_python_one(cycle):
    """The isothermal step (stiff_kernel) and stiff.integrate on the same right-hand side:
    the same substeps and stages, so the same masses up to round-off, over steps that
    include combustion and a lifted ring."""
    from ringfmu.physics import stiff

    net = gn.GasNetwork(PACK)
    state = gn.NetworkState(1e5 * net.V / (gn.R_GAS * net.temperatures(T_LAND)))
    H = np.radians(2.0) / OMEGA
    p_prev = cycle.state(0.0)[0]
    for i in range(1, 361):
        p, T = cycle.state(2.0 * i)[:2]
        lift = np.array([5e-6, 0.0, 0.0]) if 360 < 2 * i < 400 else np.zeros(3)
        bc = gn.Boundary(p_prev, p, T, 1e5, T_LAND, lift, np.zeros(3))
        fixed, V = net.fixed_areas(bc), net.volumes(bc.lift)

        def rhs(m, s):
            dm, mdot = net.rhs(m, bc, s, fixed, V)
            return dm, np.array([mdot[0], mdot @ net._into_cc])

        atol = net.ATOL_PA * V / (gn.R_GAS * net.temperatures(T_LAND))
        m, q, h = stiff.integrate(rhs, state.m, H, state.h_sub, atol, net.RTOL)
        new = net.step(state, H, bc)
        np.testing.assert_allclose(new.m, m, rtol=1e-10)
        np.testing.assert_allclose([new.m_from_cyl, new.m_to_cc],
                                   [state.m_from_cyl + q[0], state.m_to_cc + q[1]], rtol=1e-10)
        assert new.h_sub == pytest.approx(h, rel=1e-6)  # from an error estimate of differences
        state, p_prev = new, p
