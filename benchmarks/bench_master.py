"""The master on the default scenario, measured in one run, as ratios and wall times.

    python benchmarks/bench_master.py [--cycles N] [--long-cycles M]

1. The full system through FMI against the same loop over the units in-process (their
   slave objects behind the same calls: tests/master/in_process.py), one cycle at the
   scenario's step, as a ratio.
2. A long run of M cycles (default 1000) with the scenario's own long-run settings
   (replay, slow units' step): its wall time (start-up included) and its split between
   the stepped and the replayed cycles, and how far the second land's oil is from
   equilibrium (released against supplied, growth over the last tenth of the run).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ringfmu.master import cosim  # noqa: E402
from ringfmu.system import scenario  # noqa: E402
from tests.master.in_process import open_in_process  # noqa: E402

DEFAULT = ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml"


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cycles", type=int, default=1)
    ap.add_argument("--long-cycles", type=int, default=1000)
    ap.add_argument("--fmus", default=str(ROOT / "fmus"))
    args = ap.parse_args()
    sc = scenario.load_built(DEFAULT, args.fmus)
    run = lambda s, **kw: cosim.run(s, fmu_dir=args.fmus, progress=False, **kw)
    # stepping only (each run's cycles): the first run in a process also pays one-time
    # imports (torch, chemicals) that the second finds loaded
    t_fmi, fmi = timed(lambda: run(sc, cycles=args.cycles))
    t_ref, ref = timed(lambda: run(sc, cycles=args.cycles, opener=open_in_process))
    s_fmi, s_ref = sum(fmi["cycle_seconds"]), sum(ref["cycle_seconds"])
    steps = args.cycles * 720 / sc.step_deg
    print(f"full system ({len(sc.units)} units), {args.cycles} cycle(s) at {sc.step_deg:g} deg, "
          f"stepping: FMI {s_fmi:.2f} s, in-process {s_ref:.2f} s, ratio {s_fmi / s_ref:.3f} "
          f"({(s_fmi - s_ref) / steps / len(sc.units) * 1e6:.0f} us per unit per step); with "
          f"start-up {t_fmi:.1f} s and {t_ref:.1f} s")
    if args.long_cycles < 1:
        return
    t_long, res = timed(lambda: run(sc, cycles=args.long_cycles, trace_cycles=1))
    switched = [c for c, text in res["events"] if text.startswith("replay")]
    first = switched[0] if switched else args.long_cycles
    secs = res["cycle_seconds"]
    stepped, replayed = sum(secs[:first]), secs[first:]
    print(f"long run, {args.long_cycles} cycles (replay {sc.replay}, slow units every "
          f"{sc.slow_step_deg:g} deg): {t_long:.1f} s, of which start-up "
          f"{t_long - sum(secs):.1f} s, {first} stepped cycles {stepped:.1f} s "
          f"({stepped / max(first, 1):.2f} s each), {len(replayed)} replayed "
          f"{sum(replayed):.1f} s ({1e3 * sum(replayed) / max(len(replayed), 1):.1f} ms each)")
    for cycle, text in res["events"]:
        print(f"  cycle {cycle}: {text}")
    rows = res["cycles"]
    last, tenth = rows[-1], rows[-1 - len(rows) // 10]
    key = "OilTransport.m_oil_land2@end"
    supplied, released = last["OilTransport.mdot_supplied"], last["OilTransport.mdot_release"]
    print(f"  second land: {1e6 * last[key]:.4f} mg of oil ({100 * (last[key] / tenth[key] - 1):.1f} % "
          f"more than {len(rows) // 10} cycles before); released {3.6e6 * released:.4f} g/h of "
          f"{3.6e6 * supplied:.4f} g/h supplied ({100 * released / supplied:.0f} %)")


if __name__ == "__main__":
    main()
