"""Crown land film: the fluxes of seed 000 Eq. 11 and 15, the fire edge's capillary hold,
evaporation as seed 000 Eq. 19-24, mass conservation and the periodic state."""
import math

import numpy as np
import pytest

from ringfmu.physics import crown_kernel as ck
from ringfmu.physics import crown_land as cl
from ringfmu.physics import crown_settle, kinematics, liner_vapor
from ringfmu.physics import oil as oil_props
from ringfmu.physics.land_cfd import gas_viscosity
from ringfmu.physics.orifice import R_GAS

NAMES = ("docosane", "tetracosane", "hexacosane", "octacosane", "dotriacontane", "hexatriacontane")
X = np.array([0.02, 0.08, 0.25, 0.30, 0.25, 0.10])


def _land(T=520.0, n=40, species=NAMES, x=X):
    sp = tuple(liner_vapor.species_from_library(s) for s in species)
    M = np.array([s.M for s in sp])
    oil = oil_props.from_viscosity_grades(91.057e-6, 14e-6, 866.0, 1e-8)
    return cl.CrownLand(12e-3, 0.35e-3, math.pi * 0.0954, n, oil, sp, x * M / (x * M).sum(), T)


def _uniform(land, h):
    st = cl.initial_state(land)
    st.m[:] = h * land.rho * land.fresh
    return st


def _cold(T=300.0):
    """A land cold enough that nothing evaporates within a test (C36 alone)."""
    return _land(T=T, species=("hexatriacontane",), x=np.array([1.0]))


def test_inertia_moves_a_uniform_film_by_seed000_eq11_into_the_edge_bead():
    land = _cold()
    h, a, t = 5e-6, 4000.0, 2e-4
    st = cl.step(land, _uniform(land, h), cl.CrownDrive(a, 0.0, 0.0, 1e5, 400.0, 0.0), t)
    q = a * h**3 / (3.0 * land.nu)  # Eq. 11 per circumference [m^2/s]
    assert st.rim.sum() / land.rho == pytest.approx(q * t, rel=1e-3)
    # the interior cells pass on what they take: unchanged
    np.testing.assert_allclose(st.m[1:-1].sum(axis=1) / land.rho, h, rtol=1e-9)
    assert st.thrown.sum() == 0.0 and st.returned.sum() == 0.0


def test_gas_blowing_into_the_crevice_drags_the_film_down_by_seed000_eq15():
    land = _cold()
    h, mdot, p, T = 5e-6, 2e-3, 30e5, 500.0
    st = cl.step(land, _uniform(land, h), cl.CrownDrive(0.0, mdot, mdot, p, T, 0.0), 1e-4)
    beta = h / land.clearance
    mu_ratio = gas_viscosity(T) / (land.nu * land.rho)
    Q_gas = mdot / (p / (R_GAS * T) * land.circumference)
    q = mu_ratio * beta**2 * (3 + beta) / (1 - beta) ** 3 * Q_gas
    assert st.returned.sum() / land.rho == pytest.approx(q * 1e-4, rel=1e-3)
    assert st.rim.sum() == 0.0


def test_a_turbulent_crevice_drags_the_film_by_its_wall_shear_over_the_laminar_one():
    """Above Re = 2040 on 2H the drag is Eq. 15 times f Re / 24 (Blasius' Fanning f =
    0.079 Re^-0.25 over the laminar 24 / Re), continuous where the two meet."""
    land = _cold()
    h, p, T, dt = 5e-6, 30e5, 500.0, 1e-6
    beta = h / land.clearance
    mu = gas_viscosity(T)
    eq15 = mu / (land.nu * land.rho) * beta**2 * (3 + beta) / (1 - beta) ** 3

    def dragged(mdot):
        st = cl.step(land, _uniform(land, h), cl.CrownDrive(0.0, mdot, mdot, p, T, 0.0), dt)
        Q_gas = mdot / (p / (R_GAS * T) * land.circumference)
        return st.returned.sum() / land.rho / (eq15 * Q_gas * dt), 2 * mdot / (land.circumference * mu)

    ratio, re = dragged(0.1)
    assert re > 1e4 and ratio == pytest.approx(0.079 * re**0.75 / 24.0, rel=1e-3)
    at = ck.RE_TURBULENT * land.circumference * mu / 2.0  # the flow at which they meet
    below, above = dragged(at * (1 - 1e-6))[0], dragged(at * (1 + 1e-6))[0]
    assert below == pytest.approx(1.0, rel=1e-3) and above == pytest.approx(1.0, rel=1e-3)


def test_no_force_and_no_gas_leaves_a_cold_film_where_it_is():
    land = _cold()
    st0 = _uniform(land, 3e-6)
    st = cl.step(land, st0, cl.CrownDrive(0.0, 0.0, 0.0, 1e5, 400.0, 0.0), 1e-3)
    np.testing.assert_allclose(st.m, st0.m, rtol=1e-12)


def test_the_edge_holds_a_bead_up_to_bond_number_one_and_throws_off_the_rest():
    land = _cold()
    a = 5000.0
    hold = cl.bead_hold(land, a)
    r = math.sqrt(2 * hold / math.pi)
    assert land.rho * a * r**2 / land.sigma == pytest.approx(cl.BOND_CRITICAL, rel=1e-12)
    st = cl.initial_state(land)
    st.rim[:] = 3.0 * hold * land.rho
    st = cl.step(land, st, cl.CrownDrive(a, 0.0, 0.0, 1e5, 400.0, 0.0), 1e-7)
    assert st.thrown.sum() / land.rho == pytest.approx(2.0 * hold, rel=1e-3)
    # the body force away from the chamber: nothing thrown, the bead drains onto the land
    st2 = cl.initial_state(land)
    st2.rim[:] = 3.0 * hold * land.rho
    st2 = cl.step(land, st2, cl.CrownDrive(-a, 0.0, 0.0, 1e5, 400.0, 0.0), 1e-4)
    assert st2.thrown.sum() == 0.0 and st2.m[-1].sum() > 0.0
    # what was put there by hand is all the balance holds: the bead's oil moved, none lost
    assert cl.balance(land, st2) == pytest.approx(3.0 * hold * land.rho * land.circumference,
                                                  rel=1e-12)


def test_evaporation_of_a_still_film_is_seed000_eq22_with_the_crevice_coefficient():
    land = _land(T=520.0)
    p, dt = 20e5, 1e-5
    st0 = _uniform(land, 2e-6)
    st = cl.step(land, st0, cl.CrownDrive(0.0, 0.0, 0.0, p, 520.0, 0.0), dt)
    k_gas = liner_vapor.air_properties(520.0, p)[2]
    h_m = cl.NUSSELT_CREVICE * k_gas / (2 * land.clearance)
    M = np.array([s.M for s in land.species])
    chi = land.fresh / M / (land.fresh / M).sum()
    flux = liner_vapor.evaporation_flux(land.species, chi, h_m, np.array(520.0), p)
    expected = flux * dt * land.height  # per circumference
    np.testing.assert_allclose(st.evaporated, expected, rtol=1e-9)


def test_surface_tension_falls_with_temperature_as_for_a_hydrocarbon_liquid():
    cold, hot = _land(T=320.0), _land(T=520.0)
    assert 0.02 < cold.sigma < 0.032  # n-alkanes near room temperature: 25-30 mN/m
    assert hot.sigma < cold.sigma


def _engine_cycle(land, n_steps=720, supply=5e-3 / 3600):
    """A diesel's top land over one cycle: inertia, a crevice filling and emptying with
    the cylinder pressure, oil from the ring."""
    geom = kinematics.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
    omega = 2000 * math.pi / 30
    theta = np.arange(n_steps) * 720.0 / n_steps
    a = kinematics.piston_motion(geom, np.radians(theta), omega)[2]
    p = 1e5 + 80e5 * np.exp(-((theta - 365.0) / 40.0) ** 2)
    V = land.circumference * land.clearance * land.height
    mdot = np.gradient(p * V / (R_GAS * 520.0), theta) * np.degrees(omega)
    dt = math.radians(720.0 / n_steps) / omega
    return [cl.CrownDrive(float(a[j]), float(mdot[j]) + 1e-4, 1e-4, float(p[j]), 520.0, supply)
            for j in range(n_steps)], [dt] * n_steps


def test_the_film_conserves_oil_and_stays_non_negative_over_cycles():
    land = _land()
    drives, dts = _engine_cycle(land)
    rows = np.array([cl.step_row(land, d, dt) for d, dt in zip(drives, dts)])
    st = cl.initial_state(land)
    for _ in range(5):
        st = cl.run(land, st, rows)
    assert st.m.min() >= 0.0 and st.rim.min() >= 0.0
    assert abs(cl.balance(land, st)) < 1e-12 * st.supplied.sum() * land.circumference


def test_settle_finds_the_state_one_more_cycle_repeats_and_the_supply_balances():
    land = _land()
    drives, dts = _engine_cycle(land, supply=2e-2 / 3600)
    tol = 1e-6
    report = crown_settle.settle(land, cl.initial_state(land), drives, dts, tol)
    assert report.converged, report
    rows = np.array([cl.step_row(land, d, dt) for d, dt in zip(drives, dts)])
    after = cl.run(land, report.state, rows)
    supplied = (after.supplied - report.state.supplied).sum()
    out = sum((getattr(after, k) - getattr(report.state, k)).sum()
              for k in ("returned", "thrown", "evaporated"))
    assert out == pytest.approx(supplied, rel=1e-4)
    change = np.abs(after.m - report.state.m).sum() * land.dy + np.abs(after.rim - report.state.rim).sum()
    assert change <= 2 * tol * supplied


def test_the_crevice_coefficient_is_laminar_at_rest_and_grows_continuously_with_the_flow():
    land = _land()
    k = liner_vapor.air_properties(land.T, 50e5)[2]
    flows = np.linspace(0.0, 0.05, 2001)
    h = np.array([cl.crevice_coefficient(land, cl.CrownDrive(0.0, m, m, 50e5, 520.0, 0.0))
                  for m in flows])
    assert h[0] == pytest.approx(cl.NUSSELT_CREVICE * k / (2 * land.clearance), rel=1e-12)
    assert np.all(np.diff(h) >= 0.0)
    assert np.abs(np.diff(h)).max() < 0.01 * h[0]  # no jump at the laminar-turbulent crossing


def _thrown_in_a_cycle(land, rpm, h0):
    """A uniform film h0 flung by the piston alone through one cycle at 1 deg: the share of
    it thrown off, and the crank angles [deg] at which it was."""
    geom = kinematics.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
    omega = rpm * math.pi / 30
    theta = np.arange(720.0)
    a = kinematics.piston_motion(geom, np.radians(theta), omega)[2]
    st, at = _uniform(land, h0), []
    for j in range(720):
        before = st.thrown.sum()
        st = cl.step(land, st, cl.CrownDrive(float(a[j]), 0.0, 0.0, 1e5, 450.0, 0.0),
                     math.radians(1.0) / omega)
        if st.thrown.sum() > before:
            at.append(theta[j])
    return st.thrown.sum() / (h0 * land.rho * land.height), np.array(at)


def test_throw_off_takes_a_thick_film_near_tdc_and_more_of_it_at_higher_speed():
    """Seed 001 §2.3: throw-off is set by the inertia force. A film must travel the land's
    height within the deceleration near TDC (u = a h^2 / (3 nu), seed 000 Eq. 11) to reach
    the fire edge: a few microns never do, tens of microns do, and faster engines fling more."""
    land = _cold(T=450.0)
    assert _thrown_in_a_cycle(land, 6000, 5e-6)[0] == 0.0
    slow, at_slow = _thrown_in_a_cycle(land, 2000, 60e-6)
    fast, at_fast = _thrown_in_a_cycle(land, 6000, 60e-6)
    assert 0.0 < slow < fast < 1.0
    for at in (at_slow, at_fast):  # after a TDC (0 or 360 deg), while the piston decelerates
        assert np.all(at % 360.0 < 90.0)


def test_where_the_mixing_stalls_the_plain_cycles_settle(monkeypatch):
    """A mixing that makes no progress (it hands back the last iterate, as its
    extrapolations do where the map is not smooth: a film that dries and wets each
    cycle) gives way to the plain cycles after STALL cycles without a new least change;
    the state they reach repeats and balances the supply as the test above asks."""
    land = _land()
    drives, dts = _engine_cycle(land, supply=2e-2 / 3600)
    monkeypatch.setattr(crown_settle.anderson, "mix", lambda xs, gs: xs[-1])
    monkeypatch.setattr(crown_settle, "STALL", 20)
    report = crown_settle.settle(land, cl.initial_state(land), drives, dts, 1e-6)
    assert report.converged and report.cycles > 20, report
