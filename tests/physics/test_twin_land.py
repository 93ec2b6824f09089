"""A two-land oil control ring on one rigid body (physics.twin_land, seed 002 §3.4 Eq.
4 and 7 together): the twist their films hold it at, and how stiffly."""
import math

import numpy as np
import pytest

from ringfmu.physics import liner_oil as lo
from ringfmu.physics import oil, ring_film as rf, ring_liner as rl, twin_land as tl

LAND = rf.FaceProfile(0.3e-3, 0.5 / 0.02, 0.0)
PITCH = 2.7e-3
FACES = lo.RingFaces(0.018, (LAND, LAND), PITCH)
S = rl.Surfaces()
MU = 0.008
ARCMIN = math.radians(1.0 / 60.0)


def pair(loads, U, h_in):
    """Both lands solved in the sweep's order, the leading one's film feeding the other."""
    order = (0, 1) if U > 0 else (1, 0)  # the liner toward the crankcase: the top land leads
    out = {}
    for m in order:
        out[m] = c = rl.contact(LAND, loads[m], U, MU, 1e5, 1e5, h_in, S, lift_off=True)
        h_in = min(c.film.h_left, h_in)
    return out, order


def neutral(U, h_in, load=600.0):
    """The pair at half the load each, and its neutral twist and secants."""
    cs, order = pair((0.5 * load,) * 2, U, h_in)
    films = (lambda m, L, h, guess=None: rl.contact(LAND, L, U, MU, 1e5, 1e5, h, S, guess=guess),
             lambda m, h0, h: rl.carried(LAND, h0, U, MU, 1e5, 1e5, h, S))
    return lo._neutral(FACES, load, cs, None, order, h_in, U, films)


@pytest.mark.parametrize("U, h_in", [(8.0, 20e-6), (-8.0, 1e-6), (3.0, 0.6e-6)])
def test_equal_lands_at_half_the_load_each_ride_level(U, h_in):
    """The trailing land is fed the leading one's film: the flux of a flooded land, so it
    rides as a flooded land does, and two equal lands at half the load each are level
    (neutral twist 0), whatever the oil ahead of the leading land."""
    n = neutral(U, h_in)
    assert abs(n.twist) < 1e-6 * ARCMIN
    # a twist brings the upper land nearer (above) or the lower one (below): the trailing
    # land, starved as it moves off, follows the leading one, so the two sides differ
    assert n.above > 0.0 and n.below > 0.0
    assert max(n.above, n.below) > 3.0 * min(n.above, n.below)


@pytest.mark.parametrize("U, h_in", [(8.0, 20e-6), (-8.0, 1e-6)])
def test_the_secants_give_the_load_a_twist_moves_between_the_lands(U, h_in):
    """Rigid body: the lands loaded F/2 -+ S (theta - theta_f) / p ride at films that
    differ by p theta, to first order in the twist off neutral (within 15 % for 0.05', 3 %
    for 0.01'), on both sides of it."""
    n = neutral(U, h_in)
    for d, tol in ((0.01, 0.03), (-0.01, 0.03), (0.05, 0.15), (-0.05, 0.15)):
        S_side = n.above if d > 0 else n.below
        dW = S_side * d * ARCMIN / PITCH  # onto the top land
        cs, _ = pair((300.0 + dW, 300.0 - dW), U, h_in)
        geo = tl.geometric_twist((cs[0].h0, cs[1].h0), PITCH)
        assert geo - n.twist == pytest.approx(d * ARCMIN, rel=tol)


def test_the_secants_are_kept_while_the_operating_point_holds():
    n = neutral(8.0, 20e-6)
    films = (None, None)  # no solve may be asked for
    cs, order = pair((300.0, 300.0), 8.2, 20e-6)  # 2.5 % faster
    kept = lo._neutral(FACES, 600.0, cs, n, order, 20e-6, 8.2, films)
    assert (kept.above, kept.below, kept.point) == (n.above, n.below, n.point)
    assert kept.twist == tl.geometric_twist((cs[0].h0, cs[1].h0), PITCH)
    assert not tl.near((-8.0, 600.0, 20e-6), n.point)  # the other direction: new secants
    assert not tl.near((8.0, 680.0, 20e-6), n.point)  # 13 % more load


def test_a_twin_land_ring_on_the_liner_conserves_oil_and_carries_its_load():
    """liner_oil with the oil ring's lands on one body: every volume accounted for, the
    lands' loads add up to the ring's, and the neutral twist is kept per sliding
    direction, with its secants."""
    rings = (lo.RingFaces(1.35e-3, (rf.FaceProfile(2.3e-3, 0.5 / 0.18, 0.3e-3),)),
             lo.RingFaces(9.9e-3, (rf.FaceProfile(1.8e-3, 0.5 / 0.18, 0.4e-3),)),
             lo.RingFaces(0.018, (LAND, LAND), PITCH))
    liner = lo.Liner(z_max=0.018 + 1.05 * 0.1 + 2e-3, n_nodes=200)
    state = lo.initial_state(liner, 2e-6)
    start = lo.balance(liner, state)
    x_old, omega = 0.0, 2000 * math.pi / 30
    for n in range(1, 181):
        x = 0.05 * (1.0 - math.cos(math.radians(4.0 * n)))
        state, res = lo.step(liner, rings, state, S, oil.sae_10w40(), x_old, x,
                             math.radians(4.0) / omega, np.array([400.0, 300.0, 600.0]),
                             np.full(3, 1e5), np.full(3, 1e5), np.array([400.0, 300.0, 600.0]),
                             np.zeros(3), tracks=(0,))
        x_old = x
        cs = res[0][2].contacts
        if len(cs) == 2 and all(c.W_h + c.W_a > 0 for c in cs):
            assert sum(c.W_h + c.W_a for c in cs) == pytest.approx(600.0, rel=1e-6)
    np.testing.assert_allclose(lo.balance(liner, state), start, rtol=1e-9)
    assert {key[2] for key in state.neutral} == {0, 1}
    assert all(v is not None and v.above > 0.0 for v in state.neutral.values())
