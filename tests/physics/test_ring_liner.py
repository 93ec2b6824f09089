"""Radial equilibrium and friction of a ring face in mixed lubrication."""
import numpy as np
import pytest

from ringfmu.physics import oil, ring_film as rf, ring_liner as rl

FACE = rf.FaceProfile(width=1.2e-3, curvature=12.5, offset=0.1e-3)  # seed 004 top ring scale
S = rl.Surfaces()
MU = float(oil.viscosity(oil.sae_10w40(), 423.15))


def test_film_and_asperities_carry_the_load():
    c = rl.contact(FACE, 500.0, 10.0, MU, 1e5, 1e5, h_in=5e-6, s=S)
    assert c.W_h + c.W_a == pytest.approx(500.0, rel=1e-8)
    assert c.h0 > 0


def test_fast_and_light_is_hydrodynamic_slow_and_heavy_is_asperity_contact():
    fast = rl.contact(FACE, 300.0, 15.0, MU, 1e5, 1e5, h_in=5e-6, s=S)
    assert fast.W_a < 1e-3 * fast.W_h and fast.h0 > 3 * S.sigma
    reversal = rl.contact(FACE, 3e4, 0.0, MU, 1e5, 1e5, h_in=5e-6, s=S)
    assert reversal.W_h == 0.0 and reversal.W_a == pytest.approx(3e4, rel=1e-8)
    assert reversal.h0 < 2 * S.sigma  # of the order of the composite roughness (seeds 002, 004)


def test_film_thins_with_load_and_thickens_with_speed_and_viscosity():
    h = lambda load, U, mu: rl.contact(FACE, load, U, mu, 1e5, 1e5, h_in=10e-6, s=S).h0
    assert h(2000.0, 10.0, MU) < h(500.0, 10.0, MU)
    assert h(500.0, 15.0, MU) > h(500.0, 5.0, MU)
    assert h(500.0, 10.0, 2 * MU) > h(500.0, 10.0, MU)


def test_friction_follows_the_stribeck_curve_and_opposes_the_sliding():
    speeds = np.array([0.05, 0.2, 1.0, 3.0, 10.0, 20.0])
    f = np.array([rl.contact(FACE, 2000.0, U, MU, 1e5, 1e5, h_in=20e-6, s=S).friction
                  for U in speeds])
    assert np.all(f > 0)  # liner moving down drags the ring down
    coef = f / 2000.0
    i = int(np.argmin(coef))
    assert 0 < i < len(speeds) - 1  # mixed -> hydrodynamic minimum in between
    assert rl.contact(FACE, 2000.0, -3.0, MU, 1e5, 1e5, h_in=20e-6, s=S).friction < 0


def test_a_load_nothing_can_carry_is_reported():
    with pytest.raises(ValueError, match="face load = -5 N/m"):
        rl.contact(FACE, -5.0, 3.0, MU, 1e5, 1e5, h_in=5e-6, s=S)
