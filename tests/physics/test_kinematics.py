"""Slider-crank kinematics against finite differences, the textbook formula and geometry."""
import numpy as np
import pytest

from ringfmu.physics import kinematics as k

GEOM = k.CrankGeometry(bore=0.0954, stroke=0.1049, rod_length=0.173, pin_offset=0.0006,
                       compression_ratio=17.5)
OMEGA = 2000 * np.pi / 30


def test_velocity_and_acceleration_match_finite_differences_of_position():
    phi = np.linspace(0.0, 2 * np.pi, 73)
    dt = 1e-7
    x = lambda p: k.piston_motion(GEOM, p, OMEGA)[0]
    _, v, a, _ = k.piston_motion(GEOM, phi, OMEGA)
    dphi = OMEGA * dt
    v_fd = (x(phi + dphi) - x(phi - dphi)) / (2 * dt)
    a_fd = (x(phi + 20 * dphi) - 2 * x(phi) + x(phi - 20 * dphi)) / (20 * dt) ** 2
    np.testing.assert_allclose(v, v_fd, atol=1e-6 * np.abs(v).max())
    np.testing.assert_allclose(a, a_fd, atol=1e-5 * np.abs(a).max())


def test_zero_offset_equals_textbook_slider_crank():
    g = k.CrankGeometry(0.1, 0.1, 0.16, 0.0, 16.0)
    r, l = g.crank_radius, g.rod_length
    phi = np.linspace(0, 2 * np.pi, 361)
    x, v, a, _ = k.piston_motion(g, phi, OMEGA)
    lam = r / l
    root = np.sqrt(1 - lam**2 * np.sin(phi) ** 2)
    np.testing.assert_allclose(x, r * (1 - np.cos(phi)) + l * (1 - root), atol=1e-12)
    v_ref = r * OMEGA * (np.sin(phi) + lam * np.sin(2 * phi) / (2 * root))
    np.testing.assert_allclose(v, v_ref, atol=1e-9)
    a_ref = r * OMEGA**2 * (np.cos(phi) + lam * (np.cos(2 * phi) * root**2 + lam**2 * np.sin(2 * phi) ** 2 / 4)
                            / root**3)
    np.testing.assert_allclose(a, a_ref, atol=1e-6 * np.abs(a_ref).max())


@pytest.mark.parametrize("offset", [0.002, -0.002])
def test_dead_centres_shift_with_pin_offset(offset):
    g = k.CrankGeometry(0.1, 0.1, 0.16, offset, 16.0)
    phi = np.linspace(-0.2, 0.2, 400001)
    x, v, _, _ = k.piston_motion(g, phi, OMEGA)
    phi_min = phi[np.argmin(x)]
    assert phi_min == pytest.approx(g.phi_tdc, abs=2e-6)
    assert np.sign(phi_min) == -np.sign(offset)  # TDC moves against the offset
    assert k.piston_motion(g, g.phi_tdc, OMEGA)[0] == pytest.approx(0.0, abs=1e-15)
    assert k.piston_motion(g, g.phi_tdc, OMEGA)[1] == pytest.approx(0.0, abs=1e-12)
    x_bdc, v_bdc, _, _ = k.piston_motion(g, g.phi_bdc, OMEGA)
    assert x_bdc == pytest.approx(g.true_stroke, rel=1e-12)
    assert v_bdc == pytest.approx(0.0, abs=1e-12)
    assert g.true_stroke > g.stroke
    # the dead centres are not 180 deg apart with an offset: the strokes differ in duration
    assert g.phi_bdc - g.phi_tdc != pytest.approx(np.pi, abs=1e-4)


def test_volume_at_tdc_is_clearance_volume_and_ratio_is_compression_ratio():
    x_tdc = k.piston_motion(GEOM, GEOM.phi_tdc, OMEGA)[0]
    x_bdc = k.piston_motion(GEOM, GEOM.phi_bdc, OMEGA)[0]
    v_tdc = k.cylinder_volume(GEOM, x_tdc)
    v_bdc = k.cylinder_volume(GEOM, x_bdc)
    assert v_tdc == pytest.approx(GEOM.clearance_volume, rel=1e-12)
    assert v_bdc / v_tdc == pytest.approx(GEOM.compression_ratio, rel=1e-12)


def test_rod_shorter_than_crank_plus_offset_is_reported():
    g = k.CrankGeometry(0.1, 0.1, 0.051, 0.002, 16.0)
    problems = k.check_geometry(g)
    assert len(problems) == 1 and "rod_length = 0.051" in problems[0]
    assert k.check_geometry(GEOM) == []
