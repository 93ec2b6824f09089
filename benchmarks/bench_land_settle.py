"""The second land's periodic state: physics.land_settle against brute-force replay of the
same recorded cycle, measured in one run, as ratios.

    python benchmarks/bench_land_settle.py [--scenario S] [--replay-cycles N] [--step DEG]

The land's gas boundary is the scenario's second cycle of CrankKinematics, EngineCycle,
GasNetwork and RingDynamics through FMI (``ringfmu.studies.land_oil.boundary_cycle``),
taken in 10-deg means as the master hands them to the slow units; the supply is what
the scenario's RingLinerLubrication puts onto the land (``--supply``, g/h).  Replay
runs until a cycle changes the land's oil by less than ``--tol`` of its supply, or for
``--replay-cycles``; its land oil is then compared with the settled one.
"""
from __future__ import annotations

import argparse
import time

from ringfmu.physics import land_oil, land_settle
from ringfmu.studies import land_oil as study
from ringfmu.studies import units

SLOW_DEG = 10.0


def land_and_drives(scenario, step_deg, supply_g_h):
    cycle = study.boundary_cycle(scenario, step_deg=step_deg)
    params = units.parameters(scenario, "OilTransport")
    every = int(round(SLOW_DEG / step_deg))
    land, drives, _, oil = study.land_drives(cycle, params, params["phi_supply"], supply_g_h / 3.6e6,
                                             every)
    return land, drives, cycle["h"] * every, oil.rho0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=str(study.DEFAULT_SCENARIO))
    ap.add_argument("--supply", type=float, default=0.0096,
                    help="oil onto the land [g/h] (default: the default scenario's, 0.0096)")
    ap.add_argument("--step", type=float, default=1.0, help="step of the gas cycle [deg]")
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--replay-cycles", type=int, default=20000, help="most replayed cycles")
    args = ap.parse_args(argv)
    land, drives, dt, rho = land_and_drives(args.scenario, args.step, args.supply)
    land_settle.cycle(land, land_oil.initial_state(land, 0.0), drives, dt)  # compile
    t0 = time.perf_counter()
    settled, report = land_settle.settle(land, land_oil.initial_state(land, 0.0), drives, dt, tol=args.tol)
    t_settle = time.perf_counter() - t0
    t0, state, n = time.perf_counter(), land_oil.initial_state(land, 0.0), 0
    while n < args.replay_cycles:
        before, state = state, land_settle.cycle(land, state, drives, dt)
        n += 1
        if abs(land_oil.volume(land, state) - land_oil.volume(land, before)) <= args.tol * (
                state.supplied - before.supplied):
            break
    t_replay = time.perf_counter() - t0
    mg = lambda s: land_oil.volume(land, s) * rho * 1e6
    print(f"land {land.nx} x {land.ny} cells, {len(drives)} steps a cycle, supply {args.supply:g} g/h")
    print(f"settle: {t_settle:.2f} s, {report.cycles} exact cycles, converged {report.converged}, "
          f"{mg(settled):.4g} mg on the land")
    print(f"replay: {t_replay:.2f} s for {n} cycles ({t_replay / n:.3f} s a cycle), "
          f"{'settled' if n < args.replay_cycles else 'not settled'}, {mg(state):.4g} mg on the land")
    print(f"ratio settle / one replayed cycle: {t_settle / (t_replay / n):.1f}")
    print(f"ratio settle / replay: {t_settle / t_replay:.3g}")


if __name__ == "__main__":
    main()
