"""The `ringfmu` command line: build, validate, simulate, sweep, lifetime, check-physics,
train-flowfield."""
from __future__ import annotations

import argparse
import math
import sys
from dataclasses import replace
import zipfile
from pathlib import Path

from . import MODELS, SCENARIOS

DEFAULT = SCENARIOS / "isuzu_4jj1_2000rpm.toml"
ENGINE_SYSTEM = SCENARIOS / "engine_system_isuzu.toml"
EQUILIBRIUM_CYCLES = 100  # at most, by default: the fast units repeat after about 6


def _build(args):
    from .fmi.build import build
    from .master import ssp
    from .system import scenario, wiring

    paths = {p.stem: p for p in build(args.dest)}
    for path in paths.values():
        print(path)
    scenarios = [scenario.load(f, args.dest)
                 for f in sorted(SCENARIOS.glob("*.toml"), key=lambda f: f != DEFAULT)]
    pack = [s for s in scenarios if set(s.units) <= set(wiring.DEFAULT_SYSTEM)]
    print(ssp.write_ssp(Path(args.dest) / "RingPack.ssp", {u: paths[u] for u in wiring.DEFAULT_SYSTEM},
                        wiring.connections(wiring.DEFAULT_SYSTEM), pack))
    engine = scenario.load(ENGINE_SYSTEM, args.dest)  # the ring pack in an engine: crankshaft, dynamometer
    print(ssp.write_ssp(Path(args.dest) / "EngineSystem.ssp", {u: paths[u] for u in engine.units},
                        wiring.connections(engine.units), [engine], name="EngineSystem"))
    return 0


def _validate(args):
    from fmpy.validation import validate_fmu

    from .fmi.build import ensure_built

    paths = [Path(p) for p in args.fmus] or list(ensure_built(args.dest).values())
    failed = 0
    for path in paths:
        if not zipfile.is_zipfile(path):
            raise ValueError(f"{path}: {'no such file' if not path.exists() else 'not an FMU (no zip archive)'}")
        problems = validate_fmu(str(path))
        print(f"{path}: {'ok' if not problems else f'{len(problems)} problem(s)'}")
        for p in problems:
            print(f"  - {p}")
        failed += bool(problems)
    return 1 if failed else 0


def _check_outputs(out: Path, save=None, save_every=None):
    """One line now for an output that cannot be written, not after the run."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {out} is a file; it must be a folder (made if missing)")
    if save_every is not None and (save_every < 1 or not save):
        raise ValueError(f"--save-every {save_every}: needs --save F and N >= 1 cycles")
    if save:
        folder = Path(save).resolve().parent
        if not folder.is_dir():
            raise ValueError(f"--save {save}: the folder {folder} does not exist")
        if Path(save).is_dir():
            raise ValueError(f"--save {save} is a folder; it must name a file")


def _at_least(flag, value, lo, valid):
    """One line for a number given below its range (None: not given, the default holds):
    a 0 or a negative count must not fall back to a default or run a part of the work."""
    if value is not None and not value >= lo:
        raise ValueError(f"{flag} {value:g}: valid {valid}")


def _simulate(args):
    from .fmi.build import ensure_built
    from .master import cosim, results, scenario as run_scenario, ssp
    from .system import report as pack_report, scenario

    _at_least("--cycles", args.cycles, 1, ">= 1 engine cycle")
    out = Path(args.out or Path("results") / Path(args.scenario).stem)
    _check_outputs(out, args.save, args.save_every)  # before anything runs: nothing is lost at the end
    if args.tol is not None and not args.equilibrium:
        raise ValueError(f"--tol {args.tol:g} is the tolerance of --equilibrium; add --equilibrium")
    tol = 1e-3 if args.tol is None else args.tol
    if not 1e-8 <= tol <= 0.1:
        raise ValueError(f"--tol {tol:g}: valid range [1e-8, 0.1], a relative change per cycle")
    cycles = args.cycles if args.cycles is not None else (EQUILIBRIUM_CYCLES if args.equilibrium else None)
    ensure_built(args.dest)
    sc = scenario.load(args.scenario, args.dest)
    # the master steps the system as an SSP: the same file other tools load
    paths = cosim.fmu_paths(args.dest, sc.units, sc.fmu_files)
    system = ssp.write_ssp(Path(args.dest) / f"{sc.path.stem}.ssp", {u: paths[u] for u in sc.units},
                           sc.connections, [sc])
    sc = run_scenario.from_ssp(sc, system)
    if args.equilibrium:  # the slow units settle on a replayed cycle of the fast units
        sc = replace(sc, replay=True)
    out.mkdir(parents=True, exist_ok=True)
    written = []

    def write(result):  # the results first, then the state (cosim.run)
        written.append(results.write_csv(result, out / "timeseries.csv"))
        table = results.cycle_table(result, sc.displacement, sc.speed, sc.report)
        written.append(results.write_table(table, out / "cycles.csv"))
        written.append(pack_report.plot_cycle(result, out / "cycle.png", title=sc.name))
        written.append(pack_report.plot_loc(table, out / "loc.png", title=sc.name))

    result = cosim.run(sc, fmu_dir=args.dest, cycles=cycles, progress=not args.quiet,
                       save=args.save, resume=args.resume, save_every=args.save_every,
                       on_result=write, equilibrium=tol if args.equilibrium else None)
    for cycle, text in result["events"]:
        print(f"  cycle {cycle}: {text}")
    print(f"{sc.name}, last of {len(result['cycles'])} cycles:")
    for line in pack_report.summary(result):
        print("  " + line)
    print("wrote " + ", ".join(map(str, written)) + (f" and the run's state {args.save}" if args.save else ""))
    return 0


def _sweep(args):
    from .fmi.build import ensure_built
    from .sweep import arrangements, engine, report, stages
    from .system import scenario

    if args.workers < 1:
        raise ValueError(f"--workers {args.workers}: at least 1 worker process is needed "
                         f"(--serial runs without Dask)")
    if args.max_cycles is not None and args.max_cycles < 3:
        raise ValueError(f"--max-cycles {args.max_cycles}: at least 3 cycles are needed to see "
                         f"the rates repeat")
    if args.transport_cycles < 3:
        raise ValueError(f"--transport-cycles {args.transport_cycles}: at least 3 cycles are "
                         f"needed (one to record the land's inputs, two to see it settled)")
    if args.transport_cells != 0 and not 24 <= args.transport_cells <= 20000:
        raise ValueError(f"--transport-cells {args.transport_cells}: valid 0 (the unit's own "
                         f"grid) or 24 to 20000")
    if args.tol is not None and not 0.0 < args.tol < 1.0:
        raise ValueError(f"--tol {args.tol:g}: valid range (0, 1), a relative change per cycle")
    if args.step is not None and not args.step > 0.0:
        raise ValueError(f"--step {args.step:g}: valid > 0 deg, a divisor of 720 deg")
    _at_least("--threshold", args.threshold, 0.0, ">= 0 g/h")
    _at_least("--retries", args.retries, 0, ">= 0")
    _at_least("--limit", args.limit, 1, ">= 1 arrangement (omit it for all)")
    _check_outputs(Path(args.out or Path("results") / f"{Path(args.scenario).stem}_sweep"))
    if args.scheduler:
        engine.check_scheduler(args.scheduler)
    ensure_built(args.dest)
    sc = scenario.load(args.scenario, args.dest)
    phi1 = sc.start_values.get("RingDynamics", {}).get("phi_gap1", 0.0)
    try:
        arrs = (arrangements.grid(phi1, args.grid, near=(), near_top=()) if args.no_refine
                else arrangements.grid(phi1, args.grid))
    except ValueError as err:
        raise ValueError(f"--grid {args.grid:g}: {err}") from None
    step = args.step if args.step is not None else sc.step_deg
    given = {k: v for k, v in (("max_cycles", args.max_cycles), ("periodic_tol", args.tol))
             if v is not None}
    settings = stages.Settings(step_deg=step, **given,
                               threshold=args.threshold / stages.G_PER_H,
                               transport_cycles=args.transport_cycles,
                               transport_cells=args.transport_cells,
                               transport_step_deg=max(stages.Settings.transport_step_deg, step))
    out = Path(args.out or Path("results") / f"{sc.path.stem}_sweep")
    cells = f"{settings.transport_cells} cells" if settings.transport_cells else "the unit's grid"
    refined = "" if args.no_refine else f", {arrangements.refinement()}"
    print(f"{sc.name}: {len(arrs)} gap arrangements ({args.grid:g} deg grid{refined}; oil "
          f"transport on {cells}) into {out}")
    left_out = stages.left_out(sc)
    if left_out:
        print(f"  not in the sweep's stages: {', '.join(left_out)} of [system] units "
              f"(their oil paths: ringfmu simulate {Path(args.scenario).name} --equilibrium)")
    try:
        res = engine.run(sc, arrs, out, settings, fmu_dir=args.dest, workers=args.workers,
                         scheduler=args.scheduler, serial=args.serial, retries=args.retries,
                         progress=not args.quiet, limit=args.limit)
    except KeyboardInterrupt:
        raise KeyboardInterrupt(f"interrupted; the finished arrangements are kept in "
                                f"{out / 'results.jsonl'} and the same command resumes there") from None
    rows = res["rows"]
    if not rows:
        raise RuntimeError(f"no arrangement finished ({len(res['failures'])} failed)")
    table = report.ranges(rows, res["baseline"], sc)
    partial = [r for r in rows if r.get("transport_error") or r.get("crown_error")]
    print(f"{len(rows)} of {len(arrs)} arrangements done, {len(res['failures']) + len(partial)} "
          f"failed ({len(res['failures'])} this run, {len(partial)} with their oil transport "
          f"or crown land failed: scraping known, what follows from it not)")
    base = res["baseline"]
    cycles = [r["cycles"] for r in rows if "cycles" in r]
    unsettled = [r["key"] for r in rows if not r.get("periodic", True)]
    if cycles:
        print(f"periodic after {base.get('cycles', '?')} cycles (baseline), {min(cycles)}-{max(cycles)} "
              f"(scraping); {len(unsettled)} arrangements not periodic within {settings.max_cycles} "
              f"cycles{': ' + ', '.join(unsettled[:5]) if unsettled else ''}")
    if not base.get("periodic", True):
        print(f"  the baseline was not periodic within {settings.max_cycles} cycles")
    for r in table:
        print(f"  {r['mechanism']:>22}: {r['min [g/h]']:.3g} - {r['max [g/h]']:.3g} g/h "
              f"({r['min [g/kWh]']:.3g} - {r['max [g/kWh]']:.3g} g/kWh) over "
              f"{r['arrangements']} arrangements")
    for r in partial:  # scraping known, reverse flow or the crown land's paths not
        for key, what in (("transport_error", "oil transport"), ("crown_error", "crown land")):
            if r.get(key):
                print(f"  {what} failed at {r['key']}: {r[key].split(' | ')[-1]}")
    for f in res["failures"]:
        print(f"  failed {f['key']}: {f['error'].splitlines()[-1]}")
    written = (report.write_ranges(table, out / "ranges.csv"), report.write_rows(rows, out / "arrangements.csv"),
               report.plot_scraping(rows, out / "scraping.png", title=sc.name))
    print("wrote " + ", ".join(map(str, written)))
    return 0 if not (res["failures"] or partial) else 1


def _lifetime(args):
    from .fmi.build import ensure_built
    from .master.results import write_records
    from .sweep import lifetime
    from .sweep.store import Store
    from .system import scenario

    for r in args.rpm:
        if not (math.isfinite(r) and abs(r) <= 1000.0):
            raise ValueError(f"--rpm {r:g}: valid -1000 to 1000 rpm (a ring's turn about the bore axis)")
    _at_least("--near", args.near, 0.0, ">= 0 deg")
    folder = Path(args.sweep or Path("results") / f"{Path(args.scenario).stem}_sweep")
    out = Path(args.out or Path("results") / f"{Path(args.scenario).stem}_lifetime")
    _check_outputs(out)
    store = Store.existing(folder)
    swept = store.meta.get("scenario")
    if swept != Path(args.scenario).name:
        raise ValueError(f"{folder} holds a sweep of {swept}, not of {Path(args.scenario).name}; "
                         f"name its sweep with --sweep")
    base = store.baseline()
    if base is None:
        raise ValueError(f"{folder} has no baseline yet: let ringfmu sweep finish its first stage")
    ensure_built(args.dest)
    sc = scenario.load(args.scenario, args.dest)
    gaps = sc.start_values.get("RingDynamics", {})
    phi0 = args.phi0 or [gaps.get(f"phi_gap{i}", 0.0) for i in (1, 2, 3)]
    rows = list(store.results().values())
    loc_map = lifetime.LocMap.from_rows(rows, base)
    life = lifetime.follow(loc_map, phi0, args.rpm, args.hours, args.max_step)
    table = lifetime.summary(life, loc_map, args.near)
    out.mkdir(parents=True, exist_ok=True)
    written = [lifetime.write(life, out / "lifetime.csv"),
               write_records(table, out / "summary.csv"),
               lifetime.plot(life, loc_map, out / "lifetime.png", sc.name)]
    if args.animate:
        written.append(lifetime.animate(life, out / "lifetime.gif", title=sc.name))
    g = lifetime.G_PER_H
    print(f"{sc.name}: {args.hours:g} h, gaps from {' / '.join(f'{p:g}' for p in phi0)} deg turning "
          f"at {' / '.join(f'{r:g}' for r in args.rpm)} rpm, {len(life.t)} instants, the map of "
          f"{len(rows)} arrangements in {folder}")
    for r in table:
        print(f"  {r['mechanism']:>28}: {r['time average'] * g:.4g} g/h on average (sd "
              f"{r['standard deviation'] * g:.3g}, {r['least'] * g:.3g} - {r['most'] * g:.3g}); "
              f"random rotation {r['random-rotation average'] * g:.4g} g/h")
    share = next(v for k, v in table[0].items() if k.startswith("share"))
    print(f"  oil ring gap within {args.near:g} deg of the second or the top ring gap: "
          f"{100.0 * share:.2f} % of the time; liner vaporization {loc_map.vaporization[0] * g:.4g} "
          f"(top ring at rest) - {loc_map.vaporization[1] * g:.4g} g/h (turning fast)")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


def _check_physics(args):
    from .fmi.build import ensure_built
    from .validation import scorecard

    out = Path(args.out)
    if out.is_dir() or not out.resolve().parent.is_dir():
        raise ValueError(f"--out {out}: must name a file in an existing folder")
    ensure_built(args.dest)
    print(scorecard.HEADER)
    rows = scorecard.run("full" if args.full else "fast", tuple(args.only or ()), fmu_dir=args.dest)
    passed = sum(r["within 2x"] for r in rows)
    print(f"{passed} of {len(rows)} figures within 2x; wrote {scorecard.write_csv(rows, out)}")
    return 0


def _train_flowfield(args):
    from . import flowfield_training as tr

    # before any case is solved; an untrained net must not replace the shipped weights
    for flag, value in (("--n-train", args.n_train), ("--n-test", args.n_test),
                        ("--epochs", args.epochs), ("--workers", args.workers)):
        _at_least(flag, value, 1, ">= 1")
    info = tr.train(n_train=args.n_train, n_test=args.n_test, epochs=args.epochs,
                    seed=args.seed, workers=args.workers, out=args.out)
    m = info["metrics"]
    print(f"held-out MSE {m['mse']:.4g}, SSIM mean {m['ssim_mean']:.4f} (worst {m['ssim_min']:.4f}); "
          f"wrote {Path(args.out) / tr.WEIGHTS} and {Path(args.out) / tr.EXPORTED}")
    return 0


def main(argv=None) -> int:
    # --dest is taken before or after the subcommand (ringfmu build --dest DIR)
    dest = argparse.ArgumentParser(add_help=False)
    dest.add_argument("--dest", default=argparse.SUPPRESS,
                      help="folder of the built FMUs (default: fmus)")
    parser = argparse.ArgumentParser(prog="ringfmu", description=__doc__, parents=[dest])
    sub = parser.add_subparsers(dest="command", required=True)

    def command(name, **kw):
        return sub.add_parser(name, parents=[dest], **kw)

    command("build", help="build one FMU per unit into --dest").set_defaults(func=_build)
    p = command("validate", help="validate FMUs (fmpy checks and the FMI 2.0 XSD)")
    p.add_argument("fmus", nargs="*", help="FMU files (default: build and check every unit)")
    p.set_defaults(func=_validate)
    p = command("simulate", help="co-simulate a scenario through FMI")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--cycles", type=int, default=None, help="engine cycles (default: scenario's)")
    p.add_argument("--out", default=None, help="results folder (default: results/<scenario>)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--save", default=None, help="write the run's state (FMU states + master) here")
    p.add_argument("--resume", default=None, help="continue a run saved with --save")
    p.add_argument("--save-every", type=int, default=None, metavar="N",
                   help="with --save: also write the state every N cycles (a kill loses at most N)")
    p.add_argument("--equilibrium", action="store_true",
                   help="run to the periodic state of the slow units (second-land oil, liner "
                        "vapour) and its LOC by mechanism, in at most --cycles (default 100); "
                        "the fast units' periodic cycle is replayed to them")
    p.add_argument("--tol", type=float, default=None,
                   help="with --equilibrium: a cycle changes the land's oil by at most this share "
                        "of its supply, and the LOC by mechanism by this share of the total "
                        "or by under 1 ug/h (default 1e-3)")
    p.set_defaults(func=_simulate)
    from .sweep import arrangements  # plain data, no Dask

    p = command("sweep", help="LOC range over ring-gap arrangements (seed 000 §4.4), on Dask")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--grid", type=float, default=10.0, help="gap grid [deg] (default 10)")
    p.add_argument("--no-refine", action="store_true",
                   help=f"no extra {arrangements.refinement()}")
    p.add_argument("--step", type=float, default=None, help="communication step [deg] "
                   "(default: the scenario's)")
    p.add_argument("--max-cycles", type=int, default=None,
                   help="most cycles a stage runs to reach its periodic state (default 12)")
    p.add_argument("--tol", type=float, default=None,
                   help="periodic when the rates change by less than this, relative, from cycle "
                        "to cycle (default 0.01)")
    p.add_argument("--threshold", type=float, default=1.0,
                   help="oil onto the second land [g/h] above which the oil transport is run")
    p.add_argument("--transport-cycles", type=int, default=200,
                   help="most cycles of the oil transport: one records its inputs, the land "
                        "then solves for its periodic state, which two more must repeat "
                        "within 1e-3 (default 200)")
    p.add_argument("--transport-cells", type=int, default=600,
                   help="cells around the second land in the oil transport (default 600, "
                        "coarser than the gaps: reverse-flow LOC low by up to 2/3, see "
                        "docs/DESIGN.md; 0: the unit's own grid, which resolves them)")
    p.add_argument("--workers", type=int, default=2, help="local Dask worker processes")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    p.add_argument("--serial", action="store_true", help="no Dask: one arrangement after another")
    p.add_argument("--retries", type=int, default=2, help="retries of a failed arrangement")
    p.add_argument("--limit", type=int, default=None, help="stop after so many new arrangements")
    p.add_argument("--out", default=None, help="sweep folder (default: results/<scenario>_sweep); "
                   "an interrupted sweep resumes there")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_sweep)
    p = command("lifetime", help="LOC over time: the sweep's LOC map along the gaps' rotation "
                "(issue 23; the rotation speeds given)")
    p.add_argument("scenario")
    p.add_argument("--hours", type=float, required=True, help="hours of operation")
    p.add_argument("--rpm", type=float, nargs=3, required=True, metavar=("TOP", "SECOND", "OIL"),
                   help="each ring's rotation about the bore axis [rpm], + as phi grows "
                   "(measured: no unit predicts it yet)")
    p.add_argument("--phi0", type=float, nargs=3, default=None, metavar=("TOP", "SECOND", "OIL"),
                   help="start gap angles [deg] (default: the scenario's)")
    p.add_argument("--sweep", default=None, help="the sweep's folder (default: results/<scenario>_sweep)")
    p.add_argument("--max-step", type=float, default=0.5,
                   help="most a relative gap angle moves between two instants [deg]")
    p.add_argument("--near", type=float, default=4.0,
                   help="an oil ring gap this close to another gap counts as aligned [deg]")
    p.add_argument("--animate", action="store_true", help="also write lifetime.gif")
    p.add_argument("--out", default=None, help="folder (default: results/<scenario>_lifetime)")
    p.set_defaults(func=_lifetime)
    p = command("check-physics", help="the published-figure scorecard (validation/figures.toml)")
    p.add_argument("--full", action="store_true",
                   help="every figure (the sweep subsets take minutes: 8 on this 2-core machine); default: the fast ones")
    p.add_argument("--only", nargs="+", default=None, help="figure ids to run")
    p.add_argument("--out", default="scorecard.csv", help="CSV of the table (default: scorecard.csv)")
    p.set_defaults(func=_check_physics)
    p = command("train-flowfield", help="regenerate the land-CFD data and the flow-field "
                       "predictor's weights (seeded)")
    p.add_argument("--out", default=str(MODELS),
                   help="folder of the weights and model card (default: models/)")
    p.add_argument("--n-train", type=int, default=2400)
    p.add_argument("--n-test", type=int, default=60)
    p.add_argument("--epochs", type=int, default=300)
    p.add_argument("--seed", type=int, default=2025)
    p.add_argument("--workers", type=int, default=2, help="processes solving the CFD cases")
    p.set_defaults(func=_train_flowfield)
    args = parser.parse_args(argv)
    args.dest = getattr(args, "dest", "fmus")
    from fmpy.fmi1 import FMICallException

    try:
        return args.func(args)
    except FMICallException as err:
        print(f"ringfmu: error: {err} (the unit's log above names the cause)", file=sys.stderr)
        return 3
    except (ValueError, RuntimeError, FileNotFoundError) as err:
        print(f"ringfmu: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as err:
        print(f"ringfmu: {str(err) or 'interrupted'}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
