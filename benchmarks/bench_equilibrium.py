"""Time to the slow units' periodic state (`simulate --equilibrium`) against brute-force
replay to the same tolerance, measured in one run, per scenario.

    python benchmarks/bench_equilibrium.py [--scenario S ...] [--tol 1e-3]
                                          [--max-cycles N] [--slow-step DEG]

For each scenario, through FMI as `ringfmu simulate` runs it (replay on):

1. the equilibrium run, start-up included, and the wall time of one of its stepped
   cycles at the scenario's step (the median of the stepped cycles after the first);
2. brute force: the same run without the settle, replayed until one cycle changes the
   second land's oil by at most tol of its supply, or N cycles (then a lower bound);
3. the ratios (equilibrium / one stepped cycle, brute force / equilibrium) and how the
   land's oil and its LOC through the top ring gap agree.

``--slow-step`` sets the slow units' step for a scenario that names none (the default
scenario's 10 deg; otherwise they step with the fast units and replay costs as much).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ringfmu.master import cosim  # noqa: E402
from ringfmu.system import scenario  # noqa: E402

SCENARIOS = [ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml",
             ROOT / "scenarios" / "seed000_heavy_duty_diesel_1500rpm.toml"]
OIL, LOC, SUPPLY = ("OilTransport.m_oil_land2@end", "OilTransport.mdot_loc_gap1",
                    "OilTransport.mdot_supplied")


def measure(path, fmus, tol, max_cycles, slow_step):
    sc = scenario.load(path, fmus)
    if sc.slow_step_deg == sc.step_deg and slow_step:
        sc = replace(sc, slow_step_deg=slow_step)
    sc = replace(sc, replay=True)
    period = 4.0 * 3.141592653589793 / sc.speed
    t0 = time.perf_counter()
    eq = cosim.run(sc, fmu_dir=fmus, cycles=100, progress=False, trace_cycles=1, equilibrium=tol)
    t_eq = time.perf_counter() - t0
    replay_at = next(c for c, text in eq["events"] if text.startswith("replay"))
    stepped = statistics.median(eq["cycle_seconds"][1:replay_at])

    def steady(n, rows):
        supply = rows[-1][SUPPLY] * period
        return n > 3 and abs(rows[-1][OIL] - rows[-2][OIL]) <= tol * supply

    t0 = time.perf_counter()
    brute = cosim.run(sc, fmu_dir=fmus, cycles=max_cycles, progress=False, trace_cycles=1,
                      until=steady)
    t_bf = time.perf_counter() - t0
    n_bf = len(brute["cycles"])
    reached = steady(n_bf, brute["cycles"])
    a, b = eq["cycles"][-1], brute["cycles"][-1]
    print(f"{sc.name} (slow step {sc.slow_step_deg:g} deg, tol {tol:g})")
    print(f"  equilibrium: {len(eq['cycles'])} cycles, {t_eq:.1f} s (start-up included); "
          f"one stepped cycle {stepped:.2f} s; ratio {t_eq / stepped:.1f} stepped cycles")
    print(f"  brute force: {n_bf} cycles, {t_bf:.1f} s" + ("" if reached else
          " (not settled: a lower bound)") + f"; ratio brute force / equilibrium "
          f"{t_bf / t_eq:.1f}{'' if reached else ' or more'}")
    # a rate is compared to the larger of the two, or to 1e-6 of the supply when both are
    # nothing (the default scenario passes no oil up the gap)
    for label, key, scale, unit, floor in (("land oil", OIL, 1e6, "mg", 0.0),
                                           ("LOC via the top ring gap", LOC, 3.6e6, "g/h",
                                            1e-6 * b[SUPPLY])):
        ref = max(abs(a[key]), abs(b[key]), floor)
        rel = abs(a[key] - b[key]) / ref if ref else 0.0
        print(f"  {label}: equilibrium {a[key] * scale:.5g} {unit}, brute force "
              f"{b[key] * scale:.5g} {unit}, relative difference {rel:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", nargs="+", default=[str(p) for p in SCENARIOS])
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--max-cycles", type=int, default=20000)
    ap.add_argument("--slow-step", type=float, default=10.0)
    ap.add_argument("--fmus", default=str(ROOT / "fmus"))
    args = ap.parse_args()
    for path in args.scenario:
        measure(Path(path), args.fmus, args.tol, args.max_cycles, args.slow_step)


if __name__ == "__main__":
    main()
