"""The land's periodic state by pseudo-transient continuation (physics.land_settle)
against brute-force replay of the same cycle."""
from dataclasses import replace

import numpy as np
import scipy.sparse as sp
import pytest

from ringfmu.physics import land_oil, land_settle
from ringfmu.physics.land_gas import CrossSection

MU_G, MU_O, NU_O = 2.5e-5, 5e-3, 6e-6
LAND = land_oil.Land(12e-3, CrossSection(4e-3, 0.3e-3, 0.2e-3, 0.2e-3), 160, 6)
DT = 2e-3


def _cycle_drives(dt_scale=1.0):
    """Forward gas down the land, then back up the upper gap; inertia both ways; the
    streak 1 mm beside the upper gap, the groove flank partly open."""
    weights = land_oil.row_weights(LAND)
    gap_in, gap_out = LAND.opening(3e-3, 0.3e-3), LAND.opening(9e-3, 0.6e-3)
    streak = LAND.opening(4e-3, 0.3e-3)
    drives = []
    for Q, a_p in ((3e-5, -2000.0), (3e-5, 1000.0), (-2e-5, 1000.0), (-1e-5, -500.0)):
        gas = land_oil.far_field(LAND, weights, gap_in, gap_out, Q, Q, 0.0, 0.0)
        drives.append(land_oil.Drive(gas, MU_G / MU_O, NU_O, a_p, 2e-11, streak, gap_in, gap_out,
                                     0.2))
    return drives


def _rates(state, drives):
    after = land_settle.cycle(LAND, state, drives, DT)
    return np.array([after.supplied - state.supplied, after.loc - state.loc,
                     after.released_gap - state.released_gap,
                     after.released_groove - state.released_groove])


@pytest.fixture(scope="module")
def brute_force():
    """Replay from a dry land until a cycle changes the land's oil by < 1e-6 of its supply."""
    drives = _cycle_drives()
    state = land_oil.initial_state(LAND, 0.0)
    for n in range(1, 100001):
        before, state = state, land_settle.cycle(LAND, state, drives, DT)
        if n % 500 == 0 and abs(land_oil.volume(LAND, state) - land_oil.volume(LAND, before)) < (
                1e-6 * (state.supplied - before.supplied)):
            return state, n
    raise AssertionError("brute force did not settle")


def test_the_settled_land_holds_and_passes_what_brute_force_replay_gives(brute_force):
    drives = _cycle_drives()
    reference, n_brute = brute_force
    state, report = land_settle.settle(LAND, land_oil.initial_state(LAND, 0.0), drives, DT, tol=1e-6)
    assert report.converged and report.cycles < n_brute / 50
    assert land_oil.volume(LAND, state) == pytest.approx(land_oil.volume(LAND, reference), rel=5e-3)
    mine, theirs = _rates(state, drives), _rates(reference, drives)
    assert mine[1] > 0.0  # oil goes up the gap: the LOC is compared, not two zeros
    np.testing.assert_allclose(mine[1:], theirs[1:], rtol=1e-2)
    # periodic: what leaves over a cycle is what is supplied
    assert mine[1:].sum() == pytest.approx(mine[0], rel=1e-5)
    # the running balance stays zero: the oil the solve put on the land is booked
    assert report.moved > 0.0 and state.settled == pytest.approx(report.moved, rel=1e-12)
    assert land_oil.balance(LAND, state) == pytest.approx(0.0, abs=1e-12 * state.supplied + 1e-24)


def test_with_every_polishing_step_taken_back_the_plain_cycles_still_settle(brute_force, monkeypatch):
    """A step taken back is followed by plain cycles, the stepped run itself: retried from
    the same state at the shortest tau, it would repeat exactly (seed 004's second land
    ran 800 cycles so)."""
    monkeypatch.setattr(land_settle, "GROWTH", 0.0)  # every step counts as worse
    reference, _ = brute_force
    state, report = land_settle.settle(LAND, land_oil.initial_state(LAND, 0.0), _cycle_drives(), DT,
                                       tol=1e-6, max_iterations=4000)
    assert report.converged
    assert land_oil.volume(LAND, state) == pytest.approx(land_oil.volume(LAND, reference), rel=5e-3)


def test_the_cycle_average_is_one_exact_cycle_of_a_film_that_cannot_move_in_it():
    """Drives a thousandth as long: the film barely changes within the cycle, and the
    frozen-film average is the exact cycle's change to first order."""
    drives, dt = _cycle_drives(), DT * 1e-3
    rng = np.random.default_rng(3)
    h = 20e-6 * (0.5 + rng.random((LAND.ny, LAND.nx)))
    state = land_oil.FilmState(h=h.copy(), initial=float(h.sum()) * LAND.dx * LAND.dy)
    exact = land_settle.cycle(LAND, state, drives, dt).h - h
    model = land_settle.CycleAverage(LAND, drives, dt).change(h)
    scale = np.abs(exact).max()
    assert np.abs(model - exact).max() < 1e-2 * scale


def test_the_averaged_jacobian_is_its_derivative():
    drives = _cycle_drives()
    model = land_settle.CycleAverage(LAND, drives, DT)
    rng = np.random.default_rng(5)
    h = 20e-6 * (0.5 + rng.random((LAND.ny, LAND.nx)))
    v = 1e-9 * rng.standard_normal(h.shape)
    directional = (model.change(h + v) - model.change(h - v)) / 2.0
    np.testing.assert_allclose(model.jacobian(h) @ v.ravel(), directional.ravel(),
                               atol=1e-3 * np.abs(directional).max())


def test_a_cell_without_slope_bounds_its_own_step_not_the_land_s():
    """Eq. 15 goes as h^2: an empty cell fed by its neighbours has no slope, and the
    linear step sends it toward R tau.  Its change is held to its film plus the scale;
    every other cell takes its full linear step (J diagonal here: -R / (J - 1 / tau))."""
    n, tau, scale = 50, 1e3, 1e-6
    slope = np.full(n, -0.5)
    slope[7] = 0.0  # the empty cell
    J = sp.diags(slope, format="csc")
    h = np.full(n, 2e-6)
    h[7] = 0.0
    R = np.full(n, 1e-7)
    after = land_settle._step(J, R.reshape(5, 10), h.reshape(5, 10), tau, scale).ravel()
    linear = -R / (slope - 1.0 / tau)
    assert after[7] == pytest.approx(scale)  # R tau = 1e-4 m, bounded to 1 um
    others = np.arange(n) != 7
    np.testing.assert_allclose(after[others], h[others] + linear[others], rtol=1e-12)


def test_a_land_supplied_next_to_nothing_settles_at_next_to_nothing():
    """A gap arrangement that lets 1e-22 m^3/s by (round-off of a supply that is none): the
    land holds no oil to speak of, and the settle says so instead of failing on the
    round-off's own relative change."""
    drives = [replace(d, supply=1e-22) for d in _cycle_drives()]
    state, report = land_settle.settle(LAND, land_oil.initial_state(LAND, 0.0), drives, DT)
    assert report.converged
    # what is left of the averaged model's start film: under a microgram, where a supplied
    # land holds 0.1-10 mg
    assert float(state.h.sum()) * LAND.dx * LAND.dy < 1e-15
