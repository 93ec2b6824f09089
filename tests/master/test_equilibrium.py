"""`simulate --equilibrium`: the slow units' periodic state through FMI, against
brute-force replay of the same periodic cycle."""
from dataclasses import replace
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException

from ringfmu.master import cosim
from ringfmu.system import scenario

from tests.fmi.host import Host

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "isuzu_4jj1_2000rpm.toml"
UNITS = ["CrankKinematics", "EngineCycle", "GasNetwork", "OilTransport", "CrownLand",
         "LinerVaporization"]
TOL = 1e-3
CYCLE = 0.06  # [s] at 2000 rpm


def _scenario(fmu_dir, **starts):
    """A coarse land (240 x 8 cells) supplied with 7.2 g/h 5 deg beside the top ring gap
    (so some of it leaves as LOC), at 2 deg steps."""
    sc = scenario.load(DEFAULT, fmu_dir)
    values = {u: dict(sc.start_values.get(u, {})) for u in UNITS}
    values["OilTransport"].update(mdot_supply=2e-6, phi_supply=5.0, nx=240, ny=8, **starts)
    return replace(sc, units=UNITS, start_values=values, step_deg=2.0, slow_step_deg=2.0,
                   replay=True)


def _land(result, row=-1):
    c = result["cycles"][row]
    return {k: c[f"OilTransport.{k}"] for k in ("m_oil_land2@end", "mdot_supplied", "mdot_release",
                                                 "mdot_loc_gap1", "m_balance@end", "m_settled@end")}


@pytest.fixture(scope="module")
def settled(fmu_dir):
    return cosim.run(_scenario(fmu_dir), fmu_dir=fmu_dir, cycles=40, progress=False,
                     equilibrium=TOL)


def test_the_run_stops_in_the_periodic_state_with_the_oil_booked(settled):
    """Within a dozen cycles the land passes on what it gets (periodic), where as many
    stepped cycles still keep most of the supply; the settled oil is in the balance."""
    texts = [t for _, t in settled["events"]]
    assert texts[0].startswith("replay") and texts[-1].startswith("equilibrium: LOC")
    assert len(settled["cycles"]) < 12
    land = _land(settled)
    out = land["mdot_release"] + land["mdot_loc_gap1"]
    assert out == pytest.approx(land["mdot_supplied"], rel=5 * TOL)
    assert land["mdot_loc_gap1"] > 1e-3 * land["mdot_supplied"]  # LOC compared, not zeros
    assert land["m_settled@end"] > 0.5 * land["m_oil_land2@end"]
    assert abs(land["m_balance@end"]) < 1e-12 * land["m_oil_land2@end"]


def test_a_unit_fed_by_a_settling_one_settles_after_it_and_balances_too(settled):
    """The crown land takes the second land's reverse-flow oil: it settles one cycle
    after the land, on a cycle of the land's settled LOC, and in the periodic state it
    passes on what it gets (thrown off, evaporated, blown into groove 1) within tol."""
    events = [(c, t) for c, t in settled["events"] if t.startswith("equilibrium:")]
    (c0, first), (c1, second) = events[:2]
    assert "OilTransport" in first and "CrownLand" not in first
    assert "CrownLand" in second and c1 == c0 + 1
    a, b = settled["cycles"][-2], settled["cycles"][-1]
    supplied = (b["CrownLand.m_supplied@end"] - a["CrownLand.m_supplied@end"]) / CYCLE
    assert supplied == pytest.approx(b["OilTransport.mdot_loc_gap1"], rel=TOL)
    assert supplied > 1e-3 * b["OilTransport.mdot_supplied"]  # the crown land gets oil
    out = sum(b[f"CrownLand.{k}"] for k in ("mdot_throw_off", "mdot_vap_crown", "mdot_returned"))
    assert out == pytest.approx(supplied, rel=2 * TOL)


@pytest.mark.slow
def test_the_periodic_state_is_what_brute_force_replay_reaches(fmu_dir, settled):
    """Replay from a dry land until a cycle changes its oil by < TOL of the supply
    (about 300 cycles): oil on the land and LOC within 1 %."""
    def steady(n, rows):
        return n > 3 and abs(rows[-1]["OilTransport.m_oil_land2@end"]
                             - rows[-2]["OilTransport.m_oil_land2@end"]) < TOL * 2e-6 * CYCLE

    brute = cosim.run(_scenario(fmu_dir), fmu_dir=fmu_dir, cycles=3000, progress=False,
                      trace_cycles=1, until=steady)
    assert len(brute["cycles"]) > 10 * len(settled["cycles"])
    mine, theirs = _land(settled), _land(brute)
    for key in ("m_oil_land2@end", "mdot_loc_gap1", "mdot_release"):
        assert mine[key] == pytest.approx(theirs[key], rel=0.01), key


def test_a_settle_before_a_whole_cycle_is_refused_in_one_line(fmu_dir, tmp_path):
    """The unit settles on its last cycle of inputs: before it has one, fmi2Error naming
    what it has and what it needs, and the land it had is kept."""
    host = Host(Path(fmu_dir) / "OilTransport.fmu", tmp_path).initialize(mdot_supply=2e-6, nx=240,
                                                                          ny=8)
    try:
        host.fmu.doStep(0.0, CYCLE / 4)
        before = host.get("m_oil_land2")
        host.set(settle=True)
        with pytest.raises(FMICallException):
            host.fmu.doStep(CYCLE / 4, CYCLE / 4)
        assert any("settle of land 2 at t = 0.015 s" in m and "whole cycle" in m for m in host.errors()), (
            host.errors())
        assert host.get("m_oil_land2") == before > 0.0
    finally:
        host.close()


@pytest.mark.parametrize("args, text", [
    (["--tol", "1e-4"], "--tol 0.0001 is the tolerance of --equilibrium; add --equilibrium"),
    (["--equilibrium", "--tol", "0.5"], "--tol 0.5: valid range [1e-8, 0.1]")])
def test_the_command_line_refuses_a_tolerance_it_would_not_use(fmu_dir, tmp_path, capsys, args,
                                                               text):
    from ringfmu.cli import main

    code = main(["--dest", str(fmu_dir), "simulate", str(DEFAULT), "--quiet",
                 "--out", str(tmp_path / "out"), *args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and text in err[0], err
    assert not (tmp_path / "out").exists()  # nothing ran


def test_a_loc_that_is_all_but_nil_counts_as_repeating_a_real_one_must_repeat():
    # seed 000 gas engine, gaps 0/120/120 (stage C of a sweep): 1.5e-9 g/h of LOC beside a
    # 10.8 g/h supply, creeping 0.7 % a cycle for 200 cycles while the land's balance had
    # closed to 1e-7; the relative criterion alone never ended that run
    from types import SimpleNamespace

    from ringfmu.master.strategies import LOC_FLOOR, Equilibrium

    key = ("OilTransport", "mdot_loc_gap1")
    eq = Equilibrium.__new__(Equilibrium)
    eq.on, eq.tol, eq.watched, eq.stages, eq.handed, eq.seen, eq.rounds = True, TOL, [key], 1, [], {}, 1
    cycle = lambda a, b: SimpleNamespace(settle_cycle=2, cycle=10, rows=[{key: a}, {key: b}])  # noqa: E731
    assert eq.reached(cycle(4.26e-16, 4.24e-16))
    assert not eq.reached(cycle(1.0e-6, 1.0e-6 * (1 + 3 * TOL)))  # 3.6 g/h, 0.3 % apart
    assert eq.reached(cycle(1.0e-6, 1.0e-6 * (1 + 0.5 * TOL)))
    assert not eq.reached(cycle(2.36e-8, 2.36e-8 * 1.002))  # 0.085 g/h, 0.2 % apart: no
    assert LOC_FLOOR * 3.6e6 == pytest.approx(1e-6)  # 1 ug/h
    assert not eq.reached(cycle(0.0, 2 * LOC_FLOOR))  # a LOC appearing is no repeat


def test_units_that_feed_each_other_settle_in_turn_twice_and_those_they_feed_after():
    """The settle order from the connections alone: the second and third lands feed each
    other (a loop), the crown land is fed by the second land, the liner's vaporization by
    neither; no unit settles in two stages running."""
    from types import SimpleNamespace

    from ringfmu.master.strategies import settle_stages

    u = {n: SimpleNamespace(name=n) for n in ("OilTransport", "ThirdLand", "CrownLand", "Liner")}
    link = lambda s, d: (u[s], "out", u[d], "in")  # noqa: E731
    links = [link("OilTransport", "ThirdLand"), link("ThirdLand", "OilTransport"),
             link("OilTransport", "CrownLand")]
    stages = settle_stages(["OilTransport", "ThirdLand", "CrownLand", "Liner"], links)
    assert stages == [["OilTransport", "Liner"], ["ThirdLand"], ["OilTransport"], ["ThirdLand"],
                      ["CrownLand"]]
    # without the loop: one stage each along the chain
    assert settle_stages(["CrownLand", "OilTransport"], links[2:]) == [["OilTransport"], ["CrownLand"]]
    for a, b in zip(stages, stages[1:]):
        assert not set(a) & set(b)


def test_units_settle_again_while_the_oil_they_hand_each_other_changes():
    """After the stages, the cycle means linking two settling units (the land's release
    into groove 2, say) must repeat within tol of themselves: while they do not, the
    units settle once more (up to ROUNDS rounds), and the run is not in equilibrium."""
    from types import SimpleNamespace as NS

    from ringfmu.master.strategies import ROUNDS, Equilibrium

    calls = []
    fmu = NS(setBoolean=lambda vr, v: calls.append((vr, v)), setReal=lambda vr, v: None)
    settle = NS(causality="input", type="Boolean", valueReference=7)
    units = [NS(name=n, variables={"settle": settle}, fmu=fmu) for n in ("Land", "Groove")]
    links = [(units[0], "to_groove", units[1], 1), (units[1], "to_land", units[0], 2)]
    master = NS(units=units, ex=NS(links=links), replay=NS(on=True), driver=None)
    eq = Equilibrium(master, True, 1e-3, ["Land.loc"])
    assert eq.handed == [("Groove", "to_land"), ("Land", "to_groove")]
    st = NS(replaying=True, since_check=1, settle_cycle=None, cycle=0, events=[], rows=[])
    row = lambda handed: {("Land", "loc"): 1.0, ("Groove", "to_land"): 5.0,  # noqa: E731
                          ("Land", "to_groove"): handed}
    for handed in [1.0] * (eq.stages + 1) + [1.1]:  # the oil still changes after the stages
        st.rows.append(row(handed))
        eq.end_of_cycle(st)
        st.cycle += 1
    st.cycle -= 1
    assert eq.rounds == 2 and st.settle_cycle == st.cycle
    assert "round 2" in st.events[-2][1] and not eq.reached(st)
    for _ in range(eq.stages + 1):  # the second round, then the oil repeats
        st.cycle += 1
        st.rows.append(row(1.1))
        eq.end_of_cycle(st)
    assert eq.rounds == 2 and eq.reached(st)
    assert ROUNDS >= 2


def test_units_settle_again_while_a_unit_gets_other_oil_than_its_settle_saw():
    """The oil a unit gets may repeat cycle after cycle and still not be what the unit
    settled on (a land settled, then the groove feeding it settled and passes on more):
    that land is filling, so the units settle once more; a round whose settles all saw
    what they now get ends it."""
    from types import SimpleNamespace as NS

    from ringfmu.master.strategies import Equilibrium

    fmu = NS(setBoolean=lambda vr, v: None, setReal=lambda vr, v: None)
    settle = NS(causality="input", type="Boolean", valueReference=7)
    units = [NS(name=n, variables={"settle": settle}, fmu=fmu) for n in ("Land", "Groove")]
    links = [(units[0], "to_groove", units[1], 1), (units[1], "to_land", units[0], 2)]
    master = NS(units=units, ex=NS(links=links), replay=NS(on=True), driver=None)
    eq = Equilibrium(master, True, 1e-3, ["Land.loc"])
    assert eq.into == {"Land": [("Groove", "to_land")], "Groove": [("Land", "to_groove")]}
    st = NS(replaying=True, since_check=1, settle_cycle=None, cycle=0, events=[], rows=[])
    # the groove passes on 5 until its last settle of the round (stage 3, run in cycle 4:
    # after the land's last), then 6, the same cycle after cycle
    assert eq.order == [["Land"], ["Groove"], ["Land"], ["Groove"]]
    for c in range(eq.stages + 2):
        st.rows.append({("Land", "loc"): 1.0, ("Groove", "to_land"): 6.0 if c >= eq.stages else 5.0,
                        ("Land", "to_groove"): 1.0})
        eq.end_of_cycle(st)
        st.cycle += 1
    st.cycle -= 1
    assert eq.rounds == 2 and "round 2" in st.events[-2][1]
    for _ in range(eq.stages + 1):  # in round 2 every settle sees 6
        st.cycle += 1
        st.rows.append({("Land", "loc"): 1.0, ("Groove", "to_land"): 6.0, ("Land", "to_groove"): 1.0})
        eq.end_of_cycle(st)
    assert eq.rounds == 2 and not eq._stale(st) and eq.reached(st)
