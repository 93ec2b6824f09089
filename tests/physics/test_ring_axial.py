"""Ring axial motion and twist: seating, lift timing, twist stiffness (seed 002 Eq. 5-8)."""
import math

import pytest

from ringfmu.physics import ring_axial as ra

# no oil, and flanks smooth enough that contact is at the geometric stop
RING = ra.RingSection(bore=0.0954, height=2.5e-3, width=3.4e-3, clearance=0.2e-3,
                      flank_viscosity=0.0, flank_roughness=1e-12)


def loads(p_above=1e5, p_below=1e5, p_behind=1e5, a=0.0, friction=0.0):
    return ra.Loads(p_above, p_below, p_behind, a, friction)


def test_ring_under_a_downward_pressure_difference_stays_seated():
    state = ra.AxialState()
    for _ in range(50):
        state = ra.advance(RING, state, 1e-4, loads(p_above=50e5, p_behind=50e5), 0.0)
    assert (state.x, state.v, state.seat) == (0.0, 0.0, ra.LOWER)
    # the reaction equals the net downward force, w dp / 2 + m' g
    assert ra.axial_force(RING, loads(p_above=50e5)) == pytest.approx(
        RING.width * 49e5 / 2 + RING.mass_per_length * ra.G)


def test_reversed_net_force_lifts_the_ring_to_the_upper_flank():
    state = ra.advance(RING, ra.AxialState(), 1e-3, loads(p_below=3e5), 0.0)
    assert state.seat == ra.UPPER and state.x == pytest.approx(RING.clearance)
    back = ra.advance(RING, state, 1e-3, loads(p_above=3e5), 0.0)
    assert back.seat == ra.LOWER and back.x == 0.0


def test_lift_timing_matches_a_mass_under_constant_force_between_stops():
    # inertia alone: piston decelerating near TDC pulls the ring up, a_rel = a_p - g
    a_p = 3000.0
    lo = loads(a=a_p)
    accel = -ra.axial_force(RING, lo) / RING.mass_per_length
    assert accel == pytest.approx(a_p - ra.G)
    t_hit = math.sqrt(2 * RING.clearance / accel)
    mid = ra.advance(RING, ra.AxialState(), 0.5 * t_hit, lo, 0.0)
    assert mid.seat == ra.FREE
    assert mid.x == pytest.approx(0.5 * accel * (0.5 * t_hit) ** 2, rel=1e-9)
    assert mid.v == pytest.approx(accel * 0.5 * t_hit, rel=1e-9)
    before = ra.advance(RING, ra.AxialState(), 0.999 * t_hit, lo, 0.0)
    after = ra.advance(RING, ra.AxialState(), 1.001 * t_hit, lo, 0.0)
    assert before.seat == ra.FREE and after.seat == ra.UPPER


def test_squeeze_film_delays_the_landing():
    # a flank flooded over the whole clearance: the squeeze film acts all the way
    oily = ra.RingSection(**{**RING.__dict__, "flank_viscosity": 5e-3, "flank_roughness": 1e-6,
                             "flank_oil": RING.clearance, "flank_wetted": 1.0})
    lo = loads(p_below=3e5)
    dry_t = math.sqrt(2 * RING.clearance * RING.mass_per_length / -ra.axial_force(RING, lo))
    state = ra.advance(oily, ra.AxialState(), 1.5 * dry_t, lo, 0.0)
    assert state.seat == ra.FREE and 0.0 < state.x < RING.clearance
    # a thin flank film only damps the last microns: the ring lands, a little later than dry
    thin = ra.RingSection(**{**oily.__dict__, "flank_oil": 3e-6, "flank_wetted": 0.3})
    assert ra.advance(thin, ra.AxialState(), 1.0 * dry_t, lo, 0.0).seat == ra.FREE
    assert ra.advance(thin, ra.AxialState(), 10.0 * dry_t, lo, 0.0).seat == ra.UPPER


def test_twist_under_a_pure_moment_follows_the_torsional_stiffness_of_eq_8():
    E, h, w = RING.youngs_modulus, RING.height, RING.width
    D, d = RING.bore, RING.bore - 2 * w
    K = E * h**3 * math.log(D / d) / (3 * (D + d))
    assert RING.torsional_stiffness == pytest.approx(K, rel=1e-14)
    # a free ring with the groove pressure behind it: upper-flank moment dp w^2 / 12,
    # against it the face's gas pressure falling by dp over the height, dp h^2 / 12
    dp = 2e5
    theta, limited = ra.twist(RING, loads(p_above=1e5 + dp, p_below=1e5, p_behind=1e5), 0.0)
    assert theta == pytest.approx(dp * (w * w - h * h) / 12 / K, rel=1e-12) and not limited
    # the face alone (a square section has the two moments equal): no twist
    square = ra.RingSection(**{**RING.__dict__, "height": w})
    assert ra.twist(square, loads(p_above=1e5 + dp, p_below=1e5, p_behind=1e5), 0.0)[0] == \
        pytest.approx(0.0, abs=1e-15)
    assert 0.5 < math.degrees(theta) * 60 < 30  # arc-minutes, as seed 002 Fig. 30
    # seated, the flank contact reacts up to R w / 2 of it
    theta_seated, _ = ra.twist(RING, loads(p_above=1e5 + dp), reaction=1e4)
    assert theta_seated == 0.0
    # the groove limits the twist to clearance / width
    big, limited = ra.twist(RING, loads(p_above=1e9), 0.0)
    assert limited and big == pytest.approx(RING.clearance / w)


def test_pretwist_sign_is_kept():
    for sign in (1, -1):
        ring = ra.RingSection(**{**RING.__dict__, "pretwist": sign * 1e-3})
        assert ra.twist(ring, loads(), 0.0)[0] == pytest.approx(sign * 1e-3)


def test_radial_load_is_tension_plus_net_back_pressure():
    L = ra.radial_load(RING, loads(p_above=80e5, p_below=10e5, p_behind=80e5))
    assert L == pytest.approx(2 * RING.tangential_force / RING.bore + RING.height * 35e5)


def test_a_barrel_face_stiffens_the_twist_by_its_load_times_its_radius():
    """The face load's lever shortens by R theta as the twist turns the barrel's minimum
    up: theta = (K theta_0 + M) / (K + F_r R), M the moment at theta = 0 (seed 002 Eq. 7
    with the gap the twist shapes).  R = 0 is the lever held where it was; the face's own
    moment then balances where the twist brings the load under the centroid."""
    lo = loads(p_above=60e5, p_below=5e5, p_behind=60e5)
    barrel = ra.RingSection(**{**RING.__dict__, "face_radius": 0.18, "face_offset": 0.3e-3})
    lever = ra.RingSection(**{**barrel.__dict__, "face_radius": 0.0})
    K, F_r = RING.torsional_stiffness, ra.radial_load(RING, lo)
    M = K * ra.twist(lever, lo, 0.0)[0]  # the moment at theta = 0, with the face's lever
    theta, limited = ra.twist(barrel, lo, 0.0)
    assert not limited and theta == pytest.approx(M / (K + F_r * 0.18), rel=1e-12)
    assert abs(theta) < abs(M / K) / 5.0  # F_r R = 1.2e3 N m/m against K = 240
    # the moment left at that twist is K theta: the lever's moment shrank by F_r R theta
    assert M - F_r * 0.18 * theta == pytest.approx(K * theta, rel=1e-9)
    assert ra.twist(barrel, loads(), 0.0)[0] == pytest.approx(
        (RING.tension_load * 0.3e-3) / (K + RING.tension_load * 0.18), rel=1e-12)


def test_two_lands_on_one_body_hold_the_twist_at_their_neutral_twist():
    """An oil control ring's two lands resist a twist off their neutral twist theta_n
    with the film's moment S (theta - theta_n) (physics.twin_land): theta = (K theta_0 + M +
    S theta_n) / (K + S) on the side of theta_n it ends on, theta_n itself as S grows, and
    at most the whole face load on one land, F_r p / 2, in the moment."""
    ocr = ra.RingSection(**{**RING.__dict__, "land_pitch": 2.7e-3})
    lo = loads(friction=40.0)  # the friction's moment turns it: M = F w / 2
    K, M, F_r = ocr.torsional_stiffness, 40.0 * RING.width / 2.0, ra.radial_load(ocr, lo)
    assert ra.twist(ocr, lo, 0.0)[0] == pytest.approx(M / K, rel=1e-12)  # no film moment
    for S_above, S_below, theta_n in ((3e3, 1e2, 0.0), (1e2, 3e3, 4e-4), (5e4, 5e4, -1e-4)):
        twin = ra.Loads(1e5, 1e5, 1e5, 0.0, 40.0, 0.0, theta_n, (S_above, S_below))
        theta, _ = ra.twist(ocr, twin, 0.0)
        S = S_above if theta > theta_n else S_below
        assert theta == pytest.approx((M + S * theta_n) / (K + S), rel=1e-12)
        assert (theta > theta_n) == (M > K * theta_n)  # the side the moment at theta_n takes it
    stiff = ra.Loads(1e5, 1e5, 1e5, 0.0, 40.0, 0.0, 2e-4, (1e9, 1e9))
    assert ra.twist(ocr, stiff, 0.0)[0] == pytest.approx(2e-4, rel=1e-4)
    # a moment beyond what one land can take: the film's moment stops at F_r p / 2
    big = ra.Loads(1e5, 1e5, 1e5, 0.0, 4e3, 0.0, 0.0, (1e9, 1e9))
    cap = F_r * 2.7e-3 / 2.0
    theta, _ = ra.twist(ocr, big, 0.0)
    assert theta == pytest.approx((4e3 * RING.width / 2.0 - cap) / K, rel=1e-12)
