"""The `ringfmu` command line: build, validate, simulate, train-flowfield."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
DEFAULT = SCENARIOS / "isuzu_4jj1_2000rpm.toml"


def _build(args):
    from .fmi.build import build
    from .master import scenario, ssp

    paths = {p.stem: p for p in build(args.dest)}
    for path in paths.values():
        print(path)
    scenarios = [scenario.load(f) for f in sorted(SCENARIOS.glob("*.toml"), key=lambda f: f != DEFAULT)]
    order = [u for u in scenario.DEFAULT_SYSTEM if u in paths] + [u for u in paths if u not in scenario.DEFAULT_SYSTEM]
    print(ssp.write_ssp(Path(args.dest) / "RingPack.ssp", {u: paths[u] for u in order},
                        scenario.CONNECTIONS, scenarios))
    return 0


def _validate(args):
    from fmpy.validation import validate_fmu

    from .fmi.build import ensure_built

    paths = [Path(p) for p in args.fmus] or list(ensure_built(args.dest).values())
    failed = 0
    for path in paths:
        problems = validate_fmu(str(path))
        print(f"{path}: {'ok' if not problems else f'{len(problems)} problem(s)'}")
        for p in problems:
            print(f"  - {p}")
        failed += bool(problems)
    return 1 if failed else 0


def _simulate(args):
    import numpy as np

    from .master import cosim, results, scenario

    from .fmi.build import ensure_built
    from .master import ssp

    sc = scenario.load(args.scenario)
    # the master steps the system as an SSP: the same file other tools load
    paths = ensure_built(args.dest, sc.units)
    system = ssp.write_ssp(Path(args.dest) / f"{sc.path.stem}.ssp", {u: paths[u] for u in sc.units},
                           sc.connections, [sc])
    sc = scenario.from_ssp(sc, system)
    out = Path(args.out or Path("results") / sc.path.stem)
    out.mkdir(parents=True, exist_ok=True)
    result = cosim.run(sc, fmu_dir=args.dest, cycles=args.cycles, progress=not args.quiet,
                       save=args.save, resume=args.resume)
    csv_path = results.write_csv(result, out / "timeseries.csv")
    crank = sc.start_values.get("CrankKinematics", {})
    displacement = np.pi / 4 * crank.get("bore", 0.0954) ** 2 * crank.get("stroke", 0.1049)
    table = results.cycle_table(result, displacement, sc.speed)
    results.write_table(table, out / "cycles.csv")
    results.plot_loc(table, out / "loc.png", title=sc.name)
    for cycle, text in result["events"]:
        print(f"  cycle {cycle}: {text}")
    png = results.plot_cycle(result, out / "cycle.png", title=sc.name)
    print(f"{sc.name}, last of {args.cycles or sc.cycles} cycles:")
    for line in results.summary(result):
        print("  " + line)
    print(f"wrote {csv_path}, {out / 'cycles.csv'}, {png} and {out / 'loc.png'}")
    return 0


def _train_flowfield(args):
    from . import flowfield_training as tr

    info = tr.train(n_train=args.n_train, n_test=args.n_test, epochs=args.epochs,
                    seed=args.seed, workers=args.workers, out=args.out)
    m = info["metrics"]
    print(f"held-out MSE {m['mse']:.4g}, SSIM mean {m['ssim_mean']:.4f} (worst {m['ssim_min']:.4f}); "
          f"wrote {Path(args.out) / tr.WEIGHTS}")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="ringfmu", description=__doc__)
    parser.add_argument("--dest", default="fmus", help="folder of the built FMUs (default: fmus)")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("build", help="build one FMU per unit into --dest").set_defaults(func=_build)
    p = sub.add_parser("validate", help="validate FMUs (fmpy checks and the FMI 2.0 XSD)")
    p.add_argument("fmus", nargs="*", help="FMU files (default: build and check every unit)")
    p.set_defaults(func=_validate)
    p = sub.add_parser("simulate", help="co-simulate a scenario through FMI")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--cycles", type=int, default=None, help="engine cycles (default: scenario's)")
    p.add_argument("--out", default=None, help="results folder (default: results/<scenario>)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--save", default=None, help="write the run's state (FMU states + master) here")
    p.add_argument("--resume", default=None, help="continue a run saved with --save")
    p.set_defaults(func=_simulate)
    p = sub.add_parser("train-flowfield", help="regenerate the land-CFD data and the flow-field "
                       "predictor's weights (seeded)")
    p.add_argument("--out", default=str(Path(__file__).resolve().parents[2] / "models"),
                   help="folder of the weights and model card (default: models/)")
    p.add_argument("--n-train", type=int, default=800)
    p.add_argument("--n-test", type=int, default=60)
    p.add_argument("--epochs", type=int, default=300)
    p.add_argument("--seed", type=int, default=2025)
    p.add_argument("--workers", type=int, default=2, help="processes solving the CFD cases")
    p.set_defaults(func=_train_flowfield)
    args = parser.parse_args(argv)
    from fmpy.fmi1 import FMICallException

    try:
        return args.func(args)
    except FMICallException as err:
        print(f"ringfmu: error: {err} (the unit's log above names the cause)", file=sys.stderr)
        return 3
    except (ValueError, RuntimeError, FileNotFoundError) as err:
        print(f"ringfmu: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
