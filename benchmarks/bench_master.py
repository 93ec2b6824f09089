"""The master on the default scenario, measured in one run, as ratios and wall times.

    python benchmarks/bench_master.py [--cycles N] [--long-cycles M]

1. The full system through FMI against the same loop over the units in-process (their
   slave objects behind the same calls: tests/master/in_process.py), one cycle at the
   scenario's step, as a ratio.
2. A long run with periodic replay and slow units at 2 deg: wall time of M cycles and
   its split between stepped and replayed cycles, extrapolated to 1000 cycles.
"""
from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ringfmu.master import cosim, scenario  # noqa: E402
from tests.master.in_process import open_in_process  # noqa: E402

DEFAULT = ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml"


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cycles", type=int, default=1)
    ap.add_argument("--long-cycles", type=int, default=40)
    ap.add_argument("--fmus", default=str(ROOT / "fmus"))
    args = ap.parse_args()
    sc = scenario.load(DEFAULT)
    run = lambda s, **kw: cosim.run(s, fmu_dir=args.fmus, progress=False, **kw)
    t_fmi, _ = timed(lambda: run(sc, cycles=args.cycles))
    t_ref, _ = timed(lambda: run(sc, cycles=args.cycles, opener=open_in_process))
    steps = args.cycles * 720 / sc.step_deg
    print(f"full system ({len(sc.units)} units), {args.cycles} cycle(s) at {sc.step_deg:g} deg: "
          f"FMI {t_fmi:.1f} s, in-process {t_ref:.1f} s, ratio {t_fmi / t_ref:.3f} "
          f"({(t_fmi - t_ref) / steps / len(sc.units) * 1e6:.0f} us per unit per step)")
    long = replace(sc, replay=True, slow_step_deg=2.0, periodic_tol=2e-3, check_every=100)
    t_long, res = timed(lambda: run(long, cycles=args.long_cycles, trace_cycles=1))
    stepped = [c for c, text in res["events"] if text.startswith("replay")]
    first = stepped[0] if stepped else args.long_cycles
    secs = res["cycle_seconds"]
    t_stepped, replayed = sum(secs[:first]), secs[first:]
    per_replayed = sum(replayed) / max(len(replayed), 1)
    print(f"long run, replay + slow units at 2 deg: {args.long_cycles} cycles in {t_long:.1f} s; "
          f"replay from cycle {first} ({t_stepped:.0f} s stepped, {t_stepped / first:.1f} s per "
          f"cycle); {per_replayed:.2f} s per replayed cycle -> 1000 cycles "
          f"~{t_long - sum(secs) + t_stepped + per_replayed * (1000 - first):.0f} s")
    for cycle, text in res["events"]:
        print(f"  cycle {cycle}: {text}")


if __name__ == "__main__":
    main()
