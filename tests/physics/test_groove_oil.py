"""Groove oil: the balance, inertia's exact root-wall flow, the squeeze of ring pumping,
the gas's drag through a clearance, overflow and the periodic state."""
import math

import numpy as np
import pytest

from ringfmu.physics import groove_oil as go

G = go.Groove(width=2.3e-3, depth=4.0e-3, covered=3.1e-3, clearance=0.3e-3,
              circumference=math.pi * 0.0954)
NU, MU_RATIO = 5e-6, 0.01


def _drive(a_p=0.0, lift=0.0, q_in=(0.0, 0.0), q_gas=(0.0, 0.0)):
    return go.GrooveDrive(a_p, lift, q_in, q_gas, MU_RATIO, NU)


def _state(lift=0.0, **layers):
    oil = np.zeros(4)
    for name, v in layers.items():
        oil[getattr(go, name.upper())] = v
    return go.GrooveState(oil, lift)


def test_free_volume_is_the_section_less_the_rings():
    ring = (G.width - G.clearance) * G.covered
    assert G.free == pytest.approx(G.width * G.depth - ring, rel=1e-15)
    assert G.back == pytest.approx(0.9e-3, rel=1e-12)


def test_every_drive_keeps_the_balance():
    rng = np.random.default_rng(3)
    st = go.initial_state()
    for _ in range(3000):
        d = _drive(rng.normal(0, 2e4), rng.uniform(0, G.clearance), tuple(rng.uniform(0, 2e-6, 2)),
                   tuple(rng.normal(0, 5e-3, 2)))
        st = go.step(G, st, d, 1e-4)
    assert st.moved[go.SUPPLIED] > 0.0
    assert abs(go.balance(st)) < 1e-13 * st.moved[go.SUPPLIED]
    assert np.all(st.oil >= 0.0)


def test_inertia_moves_the_backs_layer_along_the_root_wall_as_eq_11_integrates_exactly():
    """dV/dt = -|a| V^3 / (3 nu B^3): V(t) = V0 / sqrt(1 + 2 K V0^2 t); ten steps make one."""
    v0, a, t = 2e-8, 1.5e4, 4e-3
    k = a / (3.0 * NU * G.back ** 3)
    exact = v0 / math.sqrt(1.0 + 2.0 * k * v0 ** 2 * t)
    one = go.step(G, _state(down_back=v0), _drive(a_p=a), t)  # decelerating at TDC: up
    assert one.oil[go.DOWN_BACK] == pytest.approx(exact, rel=1e-12)
    assert one.oil[go.UP_BACK] == pytest.approx(v0 - exact, rel=1e-12)
    st = _state(down_back=v0)
    for _ in range(10):
        st = go.step(G, st, _drive(a_p=a), t / 10)
    assert st.oil[go.DOWN_BACK] == pytest.approx(exact, rel=1e-12)
    down = go.step(G, _state(up_back=v0, lift=G.clearance), _drive(a_p=-a, lift=G.clearance), t)
    assert down.oil[go.UP_BACK] == pytest.approx(exact, rel=1e-12)  # and down, mirrored


@pytest.mark.parametrize("share", [1.0, 0.4, 0.0])
def test_ring_pumping_pushes_half_the_squeezed_oil_out_and_half_into_the_back(share):
    """The ring crosses from its lower flank to its upper one: the upper clearance closes
    from c to 0 over the oil it holds, share of what fills it."""
    v = share * G.clearance * G.covered
    st = go.step(G, _state(up_gap=v, lift=0.0), _drive(lift=G.clearance), 1e-4)
    assert st.moved[go.PUMPED_UP] == pytest.approx(0.5 * v, rel=1e-12, abs=1e-30)
    assert st.oil[go.UP_BACK] == pytest.approx(0.5 * v, rel=1e-12, abs=1e-30)
    assert st.moved[go.PUMPED_DOWN] == 0.0
    back = go.step(G, _state(down_gap=v, lift=G.clearance), _drive(lift=0.0), 1e-4)  # mirrored
    assert back.moved[go.PUMPED_DOWN] == pytest.approx(0.5 * v, rel=1e-12, abs=1e-30)


def test_a_clearance_the_ring_leaves_room_in_is_not_pumped():
    v = 0.3 * G.clearance * G.covered  # the ring stops at 2/3 c: the oil still fits
    st = go.step(G, _state(up_gap=v, lift=0.0), _drive(lift=G.clearance / 3), 1e-4)
    assert st.moved[go.PUMPED_UP] == 0.0 and st.oil[go.UP_GAP] == v


def test_gas_drag_of_a_thin_layer_follows_eq_15s_small_beta_limit():
    """beta << 1: q_oil = 3 (mu_g / mu_o) beta^2 q_gas, so dV/dt = -k V^2 with
    k = 3 mu_ratio q_gas / (L s)^2, V = V0 / (1 + k V0 t); the backward Euler steps converge
    to it.  Gas leaving takes the clearance's oil onto the land, gas coming in takes it
    into the back."""
    s, q, t = 0.3e-3, 2e-3, 0.02
    v0 = 0.01 * s * G.covered
    lift = G.clearance - s
    k = 3.0 * MU_RATIO * q / (G.covered * s) ** 2
    st = _state(up_gap=v0, lift=lift)
    for _ in range(2000):
        st = go.step(G, st, _drive(lift=lift, q_gas=(q, 0.0)), t / 2000)
    assert st.oil[go.UP_GAP] == pytest.approx(v0 / (1.0 + k * v0 * t), rel=2e-3)
    assert st.moved[go.BLOWN_UP] == pytest.approx(v0 - st.oil[go.UP_GAP], rel=1e-12)
    into = go.step(G, _state(up_gap=v0, lift=lift), _drive(lift=lift, q_gas=(-q, 0.0)), t)
    assert into.moved[go.BLOWN_UP] == 0.0
    assert 0.0 < into.oil[go.UP_BACK] == pytest.approx(v0 - into.oil[go.UP_GAP], rel=1e-12)


def test_a_full_groove_holds_its_free_volume_and_passes_the_rest_out_both_ways():
    st = go.step(G, _state(), _drive(q_in=(2.0 * G.free / 1e-4, 0.0)), 1e-4)
    assert st.oil.sum() == pytest.approx(G.free, rel=1e-12)
    assert st.moved[go.PUMPED_UP] == pytest.approx(0.5 * G.free, rel=1e-9)
    assert st.moved[go.PUMPED_DOWN] == pytest.approx(0.5 * G.free, rel=1e-9)


def _cycle(n=72, period=0.06, supply=1e-6):
    """A cycle: oil from the land above with the gas into the groove over the upper flank
    while the ring sits low; the ring crosses up near TDC and down again, inertia up
    around TDC; gas out under the ring onto the land below while the ring is up."""
    drives, dts = [], []
    for i in range(n):
        phase = 2.0 * math.pi * i / n
        up = math.cos(2.0 * phase) > 0.5
        drives.append(_drive(a_p=2e4 * math.cos(2.0 * phase), lift=G.clearance if up else 0.0,
                             q_in=(supply, 0.0), q_gas=(0.0, 1e-3) if up else (-1e-3, 0.0)))
        dts.append(period / n)
    return drives, dts


def test_the_periodic_state_repeats_and_passes_on_its_supply():
    drives, dts = _cycle()
    report = go.settle(G, go.initial_state(), drives, dts, 1e-10)
    assert report.converged and report.cycles < 300
    st = go.GrooveState(report.oil.copy(), drives[-1].lift)
    for d, dt in zip(drives, dts):
        st = go.step(G, st, d, dt)
    supplied = st.moved[go.SUPPLIED]
    assert np.abs(st.oil - report.oil).sum() < 1e-8 * supplied
    out = st.moved[[go.PUMPED_UP, go.BLOWN_UP, go.PUMPED_DOWN, go.BLOWN_DOWN]].sum()
    assert out == pytest.approx(supplied, rel=1e-7)
    assert st.moved[go.BLOWN_DOWN] > 0.0  # the way down: into the back, across, out below


def test_drain_holes_take_the_backs_oil_and_leave_the_clearances():
    st = _state(up_gap=1e-8, up_back=2e-8, down_back=3e-8)
    st = go.step(G, st, go.GrooveDrive(0.0, 0.0, (0.0, 0.0), (0.0, 0.0), MU_RATIO, NU, 5e-3), 1e-3)
    assert st.oil[go.UP_GAP] == 1e-8 and st.oil[go.UP_BACK] < 2e-8 and st.oil[go.DOWN_BACK] < 3e-8
    assert st.moved[go.DRAINED] == pytest.approx(5e-8 - st.oil[[go.UP_BACK, go.DOWN_BACK]].sum(),
                                                 rel=1e-12)
    assert abs(go.balance(st) - 6e-8) < 1e-20  # what was there at the start was not supplied


def test_the_periodic_state_is_the_same_from_an_empty_and_from_a_full_groove():
    """Started full, the groove does not stop at the first state that changes little
    beside what it holds (a hundred cycles' supply): it reaches the one it reaches from
    empty, whose outflow is the supply."""
    drives, dts = _cycle()
    empty = go.settle(G, go.initial_state(), drives, dts, 1e-6)
    full = go.settle(G, go.GrooveState(np.array([0.0, 0.4, 0.0, 0.4]) * G.free, 0.0), drives,
                     dts, 1e-6)
    assert empty.converged and full.converged
    np.testing.assert_allclose(full.oil, empty.oil, rtol=1e-4, atol=1e-9 * empty.oil.sum())
    st = go.GrooveState(full.oil.copy(), drives[-1].lift)
    for d, dt in zip(drives, dts):
        st = go.step(G, st, d, dt)
    assert st.moved[list(go.OUT)].sum() == pytest.approx(st.moved[go.SUPPLIED], rel=1e-5)


def test_a_settle_with_a_floor_passes_on_its_supply_to_within_the_floor():
    """The floor (a rate) ends a settle sooner, and what the groove passes on then differs
    from its supply by at most tol of it plus the floor over the cycle (the balance)."""
    drives, dts = _cycle()
    period, supply = sum(dts), 1e-6 * sum(dts)
    plain = go.settle(G, go.initial_state(), drives, dts, 1e-10)
    floor = 1e-3 * supply / period
    report = go.settle(G, go.initial_state(), drives, dts, 1e-10, floor)
    assert report.converged and report.cycles < plain.cycles
    st = go.GrooveState(report.oil.copy(), drives[-1].lift)
    for d, dt in zip(drives, dts):
        st = go.step(G, st, d, dt)
    out = st.moved[list(go.OUT)].sum()
    assert abs(out - st.moved[go.SUPPLIED]) <= (1e-10 + 1e-3) * st.moved[go.SUPPLIED]
