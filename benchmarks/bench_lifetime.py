"""The cost of one engine-hour of ring rotation (``ringfmu lifetime``) against that of
the periodic cycle it rests on, measured in one run.

    python benchmarks/bench_lifetime.py [--hours 1] [--rpm 0 1 2.5] [--fmus fmus]

1. One stepped cycle of the default scenario through FMI (the master, start-up left out).
2. The LOC map of the default refined grid (its 1652 arrangements; a smooth stand-in
   for their values, since the cost does not depend on them), built, then followed over
   the hours at the speeds, instants 0.5 deg of relative gap angle apart.
Prints both and their ratio per engine-hour.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from ringfmu.master import cosim  # noqa: E402
from ringfmu.sweep import arrangements, lifetime  # noqa: E402
from ringfmu.system import scenario  # noqa: E402

DEFAULT = ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--rpm", type=float, nargs=3, default=(0.0, 1.0, 2.5))
    ap.add_argument("--fmus", default=str(ROOT / "fmus"))
    args = ap.parse_args()
    sc = scenario.load_built(DEFAULT, args.fmus)
    res = cosim.run(sc, fmu_dir=args.fmus, progress=False, cycles=1)
    t_cycle = sum(res["cycle_seconds"])
    rows = [{"key": a.key, "phi1": a.phi1, "phi2": a.phi2, "phi3": a.phi3,
             "up_scraping": 1e-4 * (1.0 + np.cos(np.radians(a.phi3 - a.phi2))),
             "reverse_flow": 1e-5 * (1.0 + np.cos(np.radians(a.phi3)))}
            for a in arrangements.grid(0.0, 10.0)]
    t0 = time.perf_counter()
    loc_map = lifetime.LocMap.from_rows(rows, {"vaporization": 0.0})
    life = lifetime.follow(loc_map, (0.0, 120.0, 240.0), args.rpm, args.hours)
    lifetime.summary(life, loc_map, 4.0)
    t_life = time.perf_counter() - t0
    print(f"one stepped cycle of the default scenario at {sc.step_deg:g} deg: {t_cycle:.2f} s")
    print(f"{args.hours:g} h of rotation at {' / '.join(f'{r:g}' for r in args.rpm)} rpm over "
          f"{len(rows)} arrangements ({len(life.t)} instants, summary included): {t_life:.2f} s")
    print(f"ratio engine-hour of rotation / periodic cycle: {t_life / args.hours / t_cycle:.3f}")


if __name__ == "__main__":
    sys.exit(main())
