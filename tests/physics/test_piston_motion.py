"""Piston secondary motion: the squeeze film of a flat pad against the plate's exact
solution, rigid-body flight against M^-1 f, mirror symmetry, static equilibrium, and the
side the expansion stroke presses the piston onto."""
import math
from dataclasses import replace

import numpy as np
import pytest

from ringfmu.physics import kinematics, piston_motion as pm, roughness

B = 0.0954
GEOM = kinematics.CrankGeometry(B, 0.1049, 0.173, 0.6e-3, 17.5)
OMEGA = 2000 * math.pi / 30
PISTON = pm.Piston(
    bore=B, pin_offset=0.6e-3, m_piston=0.70, m_pin=0.39, inertia=7e-4, cg_height=8e-3,
    cg_offset=0.0, skirt_top=20e-3, skirt_bottom=-24e-3, skirt_arc=math.radians(40.0),
    clearance=20e-6, apex=-5e-3, drop_top=30e-6, drop_bottom=15e-6, mu=6e-3, sigma=1e-6,
    asperity=roughness.asperity_prefactor(1e-6, 1.114e12, 0.2e-6,
                                          roughness.composite_modulus(70e9, 0.33, 115e9, 0.26)),
    zeta=0.17)


def _plate_load_factor(a, b):
    """Squeeze load of a flat a x b plate (b the short side) over mu V a b^3 / h^3: the
    torsion function of a rectangle (Timoshenko & Goodier, Theory of Elasticity, §109)."""
    n = np.arange(1, 200, 2)
    return 1.0 - 192.0 * b / (math.pi**5 * a) * np.sum(np.tanh(n * math.pi * a / (2 * b)) / n**5)


@pytest.mark.parametrize("arc_deg, n_arc", [(5.0, 41), (2.0, 41)])
def test_squeeze_film_of_a_flat_pad_is_the_plates_exact_solution(arc_deg, n_arc):
    """No barrel, no tilt: the pad is a flat a x b plate at h = c (cos psi within 0.4 % of
    1 over +-5 deg), and its damping is dF/de_dot = -mu a b^3 / h^3 times the torsion
    factor of the rectangle (the film's force is linear in the velocity: F = D e_dot)."""
    p = replace(PISTON, drop_top=0.0, drop_bottom=0.0, skirt_arc=math.radians(arc_deg),
                n_axial=81, n_arc=n_arc)
    # approaching the thrust side (positive pressure over all of that pad)
    out = pm.Skirt(p).evaluate(pm.State(), 1e-4, 0.0, 0.0)[1]
    a = p.skirt_top - p.skirt_bottom
    b = 0.5 * p.bore * 2 * p.skirt_arc
    short, long_ = min(a, b), max(a, b)
    exact = p.mu * long_ * short**3 / p.clearance**3 * _plate_load_factor(long_, short)
    assert -out[2] == pytest.approx(exact, rel=0.01)
    assert out[0] == pytest.approx(out[2] * 1e-4, rel=1e-9)
    # its moment arm about the pin: the pad's centre height
    assert out[4] / out[2] == pytest.approx(0.5 * (p.skirt_top + p.skirt_bottom), rel=0.01)


def test_a_free_piston_accelerates_as_its_mass_matrix_says():
    """Far from the liner (5 mm of clearance: the film's damping moves it by 1e-3), a
    constant side force accelerates (e, beta) by M^-1 f: e = f_e t^2 / 2 (the pin's and the
    piston's masses, coupled to the tilt by the CG's height)."""
    p = replace(PISTON, clearance=5e-3, pin_offset=0.0)
    skirt = pm.Skirt(p)
    beta_rod = -0.05
    loads = pm.Loads(p_cyl=30e5, p_case=1e5, a_p=0.0, v_p=0.0, beta_rod=beta_rod)
    f = pm.external(p, loads, (0.0, 0.0))
    s, T = pm.State(), 2e-3
    for _ in range(100):
        s, _, _, _ = pm.advance(skirt, s, loads, T / 100, T / 100)
    acc = np.linalg.solve(p.mass_matrix, f)
    assert s.e == pytest.approx(0.5 * acc[0] * T**2, rel=0.02)
    assert s.beta == pytest.approx(0.5 * acc[1] * T**2, rel=0.02)


def _cycle(piston, mirror=1.0, cycles=1.5, step_deg=1.0):
    """(theta, e, beta, thrust pad load, anti-thrust pad load) over the cycles; ``mirror``
    -1 turns the rod and the offsets to the other side."""
    skirt, s = pm.Skirt(piston), pm.State()
    h = math.radians(step_deg) / OMEGA
    rows = []
    for k in range(int(cycles * 720 / step_deg)):
        th = (k + 1) * step_deg
        _, v, a, beta = kinematics.piston_motion(GEOM, math.radians(th % 720), OMEGA)
        p_cyl = 1e5 + 140e5 * math.exp(-(((th % 720) - 365.0) / 25.0) ** 2)
        loads = pm.Loads(p_cyl, 1e5, float(a), float(v), mirror * float(beta))
        s, out, _, _ = pm.advance(skirt, s, loads, h, h)
        rows.append((th, s.e, s.beta, -out[1][0], out[-1][0]))
    return np.array(rows)


def test_the_motion_mirrors_with_the_rod_and_the_offsets():
    """Thrust and anti-thrust pads alike: turning the rod angle, the pin offset and the CG
    offset to the other side turns e and the tilt exactly."""
    p = replace(PISTON, cg_offset=0.5e-3)
    q = replace(p, pin_offset=-p.pin_offset, cg_offset=-p.cg_offset)
    a, b = _cycle(p, cycles=0.75), _cycle(q, mirror=-1.0, cycles=0.75)
    np.testing.assert_allclose(b[:, 1], -a[:, 1], rtol=1e-9, atol=1e-12 * np.abs(a[:, 1]).max())
    np.testing.assert_allclose(b[:, 2], -a[:, 2], rtol=1e-9, atol=1e-12 * np.abs(a[:, 2]).max())
    np.testing.assert_allclose(b[:, 3], a[:, 4], rtol=1e-9, atol=1e-9 * np.abs(a[:, 3]).max())


def test_the_expansion_stroke_presses_the_piston_onto_the_thrust_side():
    """From firing TDC to 60 deg after it, the rod's side force is toward thrust: the piston
    moves there and the thrust side carries the skirt's load."""
    rows = _cycle(PISTON, cycles=1.5)
    late = rows[(rows[:, 0] > 720 + 380) & (rows[:, 0] < 720 + 420)]
    assert np.all(late[:, 1] > 0.0)
    assert np.all(late[:, 3] > 5.0 * late[:, 4])


def test_a_standing_piston_rests_where_the_skirt_balances_rod_and_gas():
    """No sliding, constant loads: once the squeeze film has drained, the skirt carries the
    rod's side force and the gas force's moment about the pin (d F_gas), to 1e-3."""
    p = PISTON
    loads = pm.Loads(p_cyl=40e5, p_case=1e5, a_p=0.0, v_p=0.0, beta_rod=-0.1)
    skirt, s = pm.Skirt(p), pm.State()
    for _ in range(400):
        s, out, _, _ = pm.advance(skirt, s, loads, 1e-3, 1e-4)
    f = pm.external(p, loads, (0.0, 0.0))
    F_rod = f[0]
    F_pads = out[1][0] + out[-1][0]
    M_pads = out[1][1] + out[-1][1]
    assert F_rod > 0.0 and s.e > 0.0  # pressed onto the thrust side
    assert F_pads == pytest.approx(-f[0], rel=1e-3)
    assert M_pads == pytest.approx(-f[1], rel=1e-3, abs=1e-3 * abs(F_rod) * p.skirt_top)
    assert abs(s.e_dot) < 1e-6


def test_a_sliding_piston_rests_where_the_skirt_also_balances_its_friction_moment():
    """Steady sliding at 5 m/s down the bore, constant loads: the pads' lateral moment
    balances the gas force's moment about the pin and that of the skirt's axial friction,
    which acts a bore radius off the axis (M_f), to 1e-3; M_f is about 1 % of it."""
    p = PISTON
    loads = pm.Loads(p_cyl=40e5, p_case=1e5, a_p=0.0, v_p=5.0, beta_rod=-0.1)
    skirt, s = pm.Skirt(p), pm.State()
    for _ in range(400):
        s, out, skirt_axial, _ = pm.advance(skirt, s, loads, 1e-3, 1e-4)
    f = pm.external(p, loads, skirt_axial)
    M_pads = out[1][1] + out[-1][1]
    M_f = skirt_axial[1]
    # the liner drags the skirt up; on the loaded thrust side that turns the crown away
    assert skirt_axial[0] > 0.0 and M_f < 0.0
    assert abs(M_f) > 5e-3 * abs(M_pads)  # five times the tolerance below
    assert M_pads == pytest.approx(-f[1], rel=1e-3)
    assert out[1][0] + out[-1][0] == pytest.approx(-f[0], rel=1e-3)


def test_a_film_without_asperities_drains_under_a_standing_load_and_is_refused():
    """No sliding, no asperities: the squeeze film alone cannot hold a standing side load,
    it drains (in some 25 ms under 14 kN) and the motion stops with an error
    rather than run the skirt through the liner."""
    p = replace(PISTON, asperity=0.0)
    loads = pm.Loads(p_cyl=100e5, p_case=1e5, a_p=0.0, v_p=0.0, beta_rod=-0.2)
    skirt, s = pm.Skirt(p), pm.State()
    with pytest.raises(RuntimeError, match="reaches through the liner"):
        for _ in range(2000):
            s, out, _, _ = pm.advance(skirt, s, loads, 1e-4, 1e-4)
    assert pm.least_film(out) > 0.0  # the last accepted state still has a film
