"""Ring-face oil film: closed form of seed 000 Eq. 3, mass balance, starvation, mirror symmetry."""
import numpy as np
import pytest

from ringfmu.physics import ring_film as rf

FACE = rf.FaceProfile(width=2.5e-3, curvature=1.92, offset=0.0)  # 3 um crown drop at the edges


@pytest.mark.parametrize("h0", [0.5e-6, 1e-6, 3e-6])
def test_flooded_parabolic_film_matches_the_closed_form(h0):
    s = rf.solve(FACE, h0, 10.0, 0.01, 1e5, 1e5, h_in=1e-3)
    q, x_exit, W = rf.parabolic_closed_form(h0, FACE.curvature, -FACE.width / 2, 10.0, 0.01)
    assert s.q == pytest.approx(q, rel=1e-4)
    assert s.xi2 - FACE.width / 2 == pytest.approx(x_exit, abs=FACE.width / (rf.N_GRID - 1))
    assert s.W == pytest.approx(W, rel=3e-4)
    # a thicker film carries less
    assert rf.solve(FACE, 2 * h0, 10.0, 0.01, 1e5, 1e5, h_in=1e-3).W < s.W


@pytest.mark.parametrize("h_in", [5e-6, 0.59e-6, 0.55e-6, 0.505e-6, 0.3e-6])
def test_oil_arriving_is_oil_passing_plus_oil_scraped(h_in):
    U = 10.0
    s = rf.solve(FACE, 1e-6, U, 0.01, 1e5, 1e5, h_in=h_in)
    assert U * h_in == pytest.approx(s.q + s.scraped, rel=1e-12)
    assert s.h_left * U == pytest.approx(s.q, rel=1e-12)
    assert s.W >= 0.0


def test_starved_inlet_load_falls_continuously_to_zero():
    loads = [rf.solve(FACE, 1e-6, 10.0, 0.01, 1e5, 1e5, h_in=h).W
             for h in (0.6e-6, 0.59e-6, 0.57e-6, 0.55e-6, 0.52e-6, 0.501e-6, 0.49e-6)]
    assert all(a >= b for a, b in zip(loads, loads[1:]))
    assert loads[0] == pytest.approx(loads[1], rel=0.15)  # no jump at the flooded limit
    assert loads[-2] < 0.01 * loads[0] and loads[-1] == 0.0


def test_reversing_the_sliding_direction_mirrors_the_solution():
    barrel = rf.FaceProfile(width=2.5e-3, curvature=1.92, offset=0.2e-3)
    mirror = rf.FaceProfile(width=2.5e-3, curvature=1.92, offset=-0.2e-3)
    up = rf.solve_sliding(barrel, 1e-6, 8.0, 0.01, 30e5, 5e5, h_in=2e-6)
    down = rf.solve_sliding(mirror, 1e-6, -8.0, 0.01, 5e5, 30e5, h_in=2e-6)
    assert down.W == pytest.approx(up.W, rel=1e-12)
    assert down.q == pytest.approx(up.q, rel=1e-12)
    assert down.F == pytest.approx(-up.F, rel=1e-12)
    sym_up = rf.solve_sliding(FACE, 1e-6, 8.0, 0.01, 1e5, 1e5, h_in=2e-6)
    sym_down = rf.solve_sliding(FACE, 1e-6, -8.0, 0.01, 1e5, 1e5, h_in=2e-6)
    assert sym_down.W == pytest.approx(sym_up.W, rel=1e-12)


def test_rough_film_tends_to_the_smooth_one_for_thick_films():
    smooth = rf.solve(FACE, 5e-6, 10.0, 0.01, 1e5, 1e5, h_in=1e-3)
    rough = rf.solve(FACE, 5e-6, 10.0, 0.01, 1e5, 1e5, h_in=1e-3, sigma=0.05e-6)
    assert rough.W == pytest.approx(smooth.W, rel=1e-3)
    rougher = rf.solve(FACE, 1e-6, 10.0, 0.01, 1e5, 1e5, h_in=1e-3, sigma=0.3e-6)
    thin = rf.solve(FACE, 1e-6, 10.0, 0.01, 1e5, 1e5, h_in=1e-3)
    assert rougher.W != pytest.approx(thin.W, rel=1e-3)


def test_squeeze_adds_load_when_the_ring_approaches():
    steady = rf.solve(FACE, 1e-6, 1.0, 0.01, 1e5, 1e5, h_in=1e-3)
    closing = rf.solve(FACE, 1e-6, 1.0, 0.01, 1e5, 1e5, h_in=1e-3, hdot=-1e-4)
    faster = rf.solve(FACE, 1e-6, 1.0, 0.01, 1e5, 1e5, h_in=1e-3, hdot=-1e-3)
    assert faster.W > closing.W > 1.1 * steady.W
    assert faster.q < closing.q < steady.q  # squeezed oil leaves through the inlet too


@pytest.mark.parametrize("offset, reverse, h_in, p1, p2", [
    (0.0, False, 1e-3, 1e5, 1e5), (0.0, False, 1e-3, 30e5, 5e5), (0.2e-3, False, 1e-3, 5e5, 30e5),
    (0.2e-3, True, 1e-3, 1e5, 1e5), (0.0, False, 0.55e-6, 1e5, 1e5), (0.2e-3, True, 0.56e-6, 10e5, 2e5),
    (0.0, False, 0.3e-6, 1e5, 1e5)])
def test_closed_form_equals_the_numerical_solve_where_both_apply(offset, reverse, h_in, p1, p2):
    face = rf.FaceProfile(width=2.5e-3, curvature=1.92, offset=offset)
    num = rf.solve(face, 1e-6, 10.0, 0.01, p1, p2, h_in, reverse=reverse)
    cf = rf.solve_closed_form(face, 1e-6, 10.0, 0.01, p1, p2, h_in, reverse=reverse)
    assert cf.W == pytest.approx(num.W, rel=1e-3, abs=1e-6)
    assert cf.q == pytest.approx(num.q, rel=1e-4)
    assert cf.F == pytest.approx(num.F, rel=1e-2, abs=1e-9)
    assert cf.xi1 == pytest.approx(num.xi1, abs=1e-6)


def test_barus_viscosity_raises_the_load_and_vanishes_with_alpha():
    args = (FACE, 1e-6, 10.0, 0.01, 1e5, 1e5, 1e-3)
    iso = rf.solve(*args)
    assert rf.solve(*args, alpha=1e-14).W == pytest.approx(iso.W, rel=1e-5)
    piezo = rf.solve(*args, alpha=1e-8)
    assert piezo.W > iso.W and piezo.p_max > iso.p_max
    cf = rf.solve_closed_form(*args, alpha=1e-8)
    assert cf.W == pytest.approx(piezo.W, rel=2e-3)


def test_pure_squeeze_carries_a_load_proportional_to_the_approach_speed():
    a = rf.solve(FACE, 1e-6, 0.0, 0.01, 1e5, 1e5, 1e-3, hdot=-1e-4)
    b = rf.solve(FACE, 1e-6, 0.0, 0.01, 1e5, 1e5, 1e-3, hdot=-2e-4)
    assert a.W > 0 and b.W == pytest.approx(2 * a.W, rel=1e-3)
    assert a.F == pytest.approx(0.0, abs=1e-9 * a.W)  # no sliding, only the symmetric squeeze


def test_taper_face_passes_oil_up_and_scrapes_it_down():
    # a nearly flat face whose minimum is at its lower edge, receding upward
    taper = rf.FaceProfile(width=1.8e-3, curvature=0.2, offset=0.9e-3, taper=0.01)
    up = rf.solve_sliding(taper, 1e-6, 5.0, 0.01, 1e5, 1e5, h_in=3e-6)     # piston moving up
    down = rf.solve_sliding(taper, 1e-6, -5.0, 0.01, 1e5, 1e5, h_in=3e-6)  # piston moving down
    assert up.h_left > 1.5 * down.h_left
    assert down.scraped > up.scraped


@pytest.mark.parametrize("h_in, hdot, p1, p2", [
    (1e-3, 0.0, 1e5, 1e5), (1e-3, -2e-4, 30e5, 5e5), (0.7e-6, -2e-5, 5e5, 20e5),
    (0.6e-6, 0.0, 1e5, 1e5), (0.6e-6, -2e-5, 5e5, 20e5), (0.6e-6, -2e-5, 20e5, 5e5),
    (0.55e-6, 0.0, 1e5, 1e5)])
def test_direct_inlet_equals_the_root_search_of_the_exit_condition(h_in, hdot, p1, p2):
    """The flux and meniscus from the pressure integrals solve the same Reynolds exit
    condition as the search on the exit mismatch, to the face grid."""
    face = rf.FaceProfile(width=2.5e-3, curvature=1.92, offset=0.3e-3)
    kernel = rf.film_kernel
    P = kernel.film_parameters(face.width, face.curvature, face.offset, face.taper, 1e-6, 2.0,
                               hdot, 0.01, 0.224e-6, p1, p2, False, 0.0, rf.N_GRID)
    status, x_direct, q_direct = kernel.direct_inlet(P, h_in, *(np.empty(rf.N_GRID) for _ in range(4)))
    assert status == kernel.FILM
    status, x_search, q_search = kernel.search_inlet(P, h_in)
    assert status == kernel.FILM
    assert q_direct == pytest.approx(q_search, rel=2e-5)
    assert x_direct == pytest.approx(x_search, abs=0.1 * face.width / (rf.N_GRID - 1))
    assert (x_direct > 0.0) == (h_in < 0.65e-6)  # the thin supply sets a meniscus
