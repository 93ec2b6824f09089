"""Liner oil vaporization (seed 000 Eq. 19-24) against analytic depletion and conservation."""
import math

import numpy as np
import pytest

from ringfmu.physics import liner_vapor as lv

C16 = lv.species_from_library("hexadecane")
C28 = lv.species_from_library("octacosane")


def test_antoine_fit_of_the_library_data_matches_polings_antoine_for_hexadecane():
    """Poling, Prausnitz & O'Connell Antoine for n-C16 (log10 Pa, K), 431-594 K."""
    for T in (450.0, 500.0, 550.0):
        poling = 10.0 ** (9.15357 - 1830.51 / (T - 118.7))
        assert C16.p_sat(T) == pytest.approx(poling, rel=0.06)


def test_unknown_species_is_refused():
    with pytest.raises(ValueError, match="not known"):
        lv.species_from_library("unobtainium oil")


def test_one_species_depletes_linearly_then_stops_as_the_analytic_solution():
    """chi = 1 while any oil is left: constant flux, m(t) = m0 - F t until dry."""
    m0, h_gas, T, p, dt = 2e-4, 800.0, np.array([480.0]), 3e5, 1e-4
    F = lv.evaporation_flux([C16], np.array([[1.0]]), h_gas, T, p)[0, 0]
    mass = np.array([[m0]])
    t_dry = m0 / F
    for k in range(1, int(1.5 * t_dry / dt)):
        mass, _ = lv.evaporate([C16], mass, h_gas, T, p, dt, np.array([True]))
        assert mass[0, 0] == pytest.approx(max(m0 - F * k * dt, 0.0), abs=1e-12 * m0)
    assert mass[0, 0] == 0.0


def test_zero_vapour_pressure_gives_zero_rate_and_the_rate_rises_with_temperature():
    inert = lv.Species("inert", 500.0, -60.0, 1000.0, 0.0, 800.0)  # p_sat ~ 1e-60 Pa
    assert lv.evaporation_flux([inert], np.array([[1.0]]), 800.0, np.array([500.0]), 1e5)[0, 0] < 1e-50
    T = np.linspace(350.0, 550.0, 21)
    rate = lv.evaporation_flux([C28], np.ones((21, 1)), 800.0, T, 2e5)[:, 0]
    assert np.all(np.diff(rate) > 0)


def test_rate_falls_with_cylinder_pressure_as_raoult_and_fuller_say():
    """eps ~ 1/p and D ~ 1/p, rho ~ p: g eps ~ p^(-1) p^(2/3 - 2/3)... = p^-1 at fixed h."""
    r1, r2 = (lv.evaporation_flux([C28], np.array([[1.0]]), 800.0, np.array([450.0]), p)[0, 0]
              for p in (1e5, 4e5))
    assert r1 / r2 == pytest.approx(4.0, rel=1e-9)


def _run_cycle(state, liner, species, fresh, ring_speed_deg=0.0, phi0=0.0):
    """One cycle at 1 deg; the top ring gap turns ring_speed_deg per crank degree."""
    omega = 2000 * math.pi / 30
    h = math.radians(1.0) / omega
    x_prev = 0.0
    for i in range(720):
        theta = math.radians(i + 1.0)
        x = 0.05245 * (1 - math.cos(theta))
        p = 1e5 + 60e5 * math.exp(-((i - 360) / 30.0) ** 2)
        state = lv.vapor_step(liner, state, species, fresh, np.full(liner.z.size, 5e-6), 1e-6, x_prev,
                              x, 0.018, phi0 + ring_speed_deg * i, 12.0, 600.0, p, h)
        x_prev = x
    return state


def test_every_species_is_conserved_over_cycles():
    species = [C16, C28]
    liner = lv.make_liner(0.1049, 0.018, 470.0, 390.0, math.pi * 0.0954, n_z=60, n_phi=36)
    fresh = np.array([0.1, 0.9]) * 850.0
    state = lv.initial_vapor_state(liner, 2)
    for _ in range(3):
        state = _run_cycle(state, liner, species, fresh, ring_speed_deg=0.05, phi0=36.0 * _)
    total = lv.film_mass(liner, state) + state.evap_below + state.evap_dry + state.taken - state.laid
    np.testing.assert_allclose(total, 0.0, atol=1e-13 * state.laid.max())
    assert np.all(state.evap_below > 0) and np.all(state.evap_dry > 0)
    assert state.evap_below[0] / state.evap_below[1] > 10.0  # the light species dominates


def test_dry_region_rate_rises_with_ring_rotation():
    """Seed 000 Fig. 19: a turning vortex leaves oil in more places, the more the faster
    it turns (0 to 144 deg per cycle)."""
    liner = lv.make_liner(0.1049, 0.018, 470.0, 390.0, math.pi * 0.0954, n_z=60, n_phi=36)
    fresh = np.array([0.1, 0.9]) * 850.0
    dry = []
    for speed in (0.0, 0.05, 0.1, 0.2):  # deg per step: 0 to 144 deg per cycle
        state = lv.initial_vapor_state(liner, 2)
        for n in range(4):
            state = _run_cycle(state, liner, [C16, C28], fresh, ring_speed_deg=speed, phi0=720.0 * speed * n)
        dry.append(state.evap_dry.sum())
    assert np.all(np.diff(dry) > 0.0) and dry[-1] > 1.1 * dry[0]
