"""Our master against libcosim stepping the same SSP, in one run.

    python benchmarks/bench_libcosim.py [--steps N]

Both step CrankKinematics -> EngineCycle (cheap units: the time per unit and step is
mostly the master's and the FMI call's) for N steps of 0.5 deg at 2000 rpm, from the
same .ssp (libcosim: its fixed-step algorithm; ours: Gauss-Seidel through fmpy).
"""
from __future__ import annotations

import argparse
import math
import tempfile
import time
import zipfile
from pathlib import Path

from ringfmu.fmi.build import ensure_built
from ringfmu.master import cosim, scenario as run_scenario, ssp
from ringfmu.system import scenario

ROOT = Path(__file__).resolve().parents[1]
UNITS = ["CrankKinematics", "EngineCycle"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=2880)
    ap.add_argument("--fmus", default=str(ROOT / "fmus"))
    args = ap.parse_args()
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    sc = scenario.load_built(ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml", args.fmus)
    sc = sc.subsystem(UNITS)
    paths = ensure_built(args.fmus, UNITS)
    h = math.radians(sc.step_deg) / sc.speed  # [s]
    with tempfile.TemporaryDirectory() as tmp:
        path = ssp.write_ssp(Path(tmp) / "pair.ssp", {u: paths[u] for u in UNITS}, sc.connections, [sc])
        folder = Path(tmp) / "pair"
        zipfile.ZipFile(path).extractall(folder)
        ex = CosimExecution.from_ssp_file(ssp_path=str(folder), step_size=int(round(h * 1e9)))
        ex.simulate_until(int(round(h * 1e9)))  # initialization and the first step
        t0 = time.perf_counter()
        ex.simulate_until(int(round((args.steps + 1) * h * 1e9)))
        t_lib = time.perf_counter() - t0
        master = cosim.Master(run_scenario.from_ssp(sc, path), args.fmus)
        try:
            master.initialize()
            master.advance()
            t0 = time.perf_counter()
            for _ in range(args.steps):
                master.advance()
            t_ours = time.perf_counter() - t0
        finally:
            master.close()
    per_lib = t_lib / args.steps / len(UNITS) * 1e6
    per_ours = t_ours / args.steps / len(UNITS) * 1e6
    print(f"{len(UNITS)} units from one .ssp, {args.steps} steps of {sc.step_deg:g} deg: libcosim "
          f"{per_lib:.1f} us per unit per step, ours {per_ours:.1f} us; ratio ours/libcosim "
          f"{per_ours / per_lib:.2f}")


if __name__ == "__main__":
    main()
