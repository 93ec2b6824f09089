"""Liner oil vaporization over cycles (seed 000 §4.2, Fig. 18-19, Table 1-2).

    python -m ringfmu.studies.liner_vapor [--scenario S] [--T-top 180 200 ...] [--ring-rpm 0 5 ...]

Everything about the liner and the oil is the scenario's (the LinerVaporization
parameters it gives); ``--T-top`` only moves its temperature profile.

1. One cycle of cylinder pressure and Woschni coefficient from CrankKinematics and
   EngineCycle through FMI.
2. The LinerVaporization unit's physics replays it in-process: the rate below the dry
   region (periodic after one cycle: the oil control ring refreshes it) for several
   liner temperatures, split by stroke and by species; the dry region for several top
   ring rotation speeds over many cycles (the vortex sector turns with the ring).
"""
from __future__ import annotations

import argparse
import math

import numpy as np
from tqdm import tqdm

from ..master import cosim
from ..system import scenario as sc
from ..physics import liner_vapor as lv
from ..physics import oil as oil_props
from . import units
from .land_oil import DEFAULT_SCENARIO

STROKES = ("intake", "compression", "expansion", "exhaust")


def gas_cycle(path=DEFAULT_SCENARIO, step_deg=1.0, fmu_dir="fmus"):
    """Cylinder pressure, Woschni h and piston position over one cycle, through FMI."""
    s = sc.load_built(path, fmu_dir)
    units = ["CrankKinematics", "EngineCycle"]
    s = s.subsystem(units, step_deg=step_deg)
    cols = cosim.run(s, fmu_dir=fmu_dir, cycles=1, progress=False)["columns"]
    n = int(round(720.0 / step_deg))
    get = lambda key: np.asarray(cols[key])[1:n + 1]
    return dict(h=math.radians(step_deg) / s.speed, p=get("EngineCycle.p_cyl"),
                h_gas=get("EngineCycle.h_gas"), x_p=get("CrankKinematics.x_p"),
                theta=get("CrankKinematics.theta"))


def run(cycle, params, n_cycles=1, ring_rpm=0.0, h_film=5e-6, T_top=None, quiet=False):
    """Replay the cycle on the liner the scenario gives (``params``: the LinerVaporization
    unit's parameters, :func:`..studies.units.parameters`: bore, stroke, oil ring
    position, liner temperatures, species and fractions, vortex); per-cycle evaporated
    mass below / dry and per species of the last.  ``T_top`` [K] moves the liner's
    temperature profile up or down, its gradient kept."""
    p = params
    shift = 0.0 if T_top is None else T_top - p["T_liner_top"]
    T_top, T_bdc = p["T_liner_top"] + shift, p["T_liner_bdc1"] + shift
    species = [lv.species_from_library(n.strip()) for n in p["species"].split(",")]
    x = np.array([p[f"x{k}"] for k in range(1, len(species) + 1)])
    oil = oil_props.from_viscosity_grades(p["nu40"], p["nu100"], p["rho40"], p["alpha0"])
    fresh = float(oil_props.density(oil, 0.5 * (T_top + T_bdc))) * lv.mass_fractions(species, x)
    z_ocr = p["z_ocr"]
    liner = lv.make_liner(p["stroke"], z_ocr, T_top, T_bdc, math.pi * p["bore"])
    state = lv.initial_vapor_state(liner, len(species))
    h_below = np.full(liner.z.size, h_film)
    deg_per_step = math.degrees(ring_rpm * 2 * math.pi / 60.0 * cycle["h"])
    by_stroke = np.zeros((4, len(species)))
    per_cycle = []
    x_prev, phi = float(cycle["x_p"][-1]), p["phi_gap1"]
    for n in tqdm(range(n_cycles), desc=f"{ring_rpm:g} rpm, {T_top - 273.15:.0f} degC", leave=False,
                  disable=quiet):
        start = state.evap_below.copy(), state.evap_dry.copy()
        for k in range(len(cycle["p"])):
            phi += deg_per_step
            before = state.evap_below + state.evap_dry
            state = lv.vapor_step(liner, state, species, fresh, h_below, p["h_vortex"], x_prev,
                                  float(cycle["x_p"][k]), z_ocr, phi, p["vortex_width"],
                                  float(cycle["h_gas"][k]), float(cycle["p"][k]), cycle["h"])
            x_prev = float(cycle["x_p"][k])
            if n == n_cycles - 1:
                by_stroke[int(cycle["theta"][k] // 180.0) % 4] += state.evap_below + state.evap_dry - before
        per_cycle.append((state.evap_below - start[0], state.evap_dry - start[1]))
    t_cycle = cycle["h"] * len(cycle["p"])
    below, dry = per_cycle[-1]
    return dict(below=below / t_cycle, dry=dry / t_cycle, by_stroke=by_stroke / t_cycle,
                dry_history=np.array([d.sum() for _, d in per_cycle]) / t_cycle,
                names=[s.name for s in species], T=(T_top, T_bdc),
                balance=float((lv.film_mass(liner, state) + state.evap_below + state.evap_dry
                               + state.taken - state.laid).sum()))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default=str(DEFAULT_SCENARIO))
    p.add_argument("--T-top", type=float, nargs="+", default=None,
                   help="liner temperature at the top ring's TDC [degC], the scenario's profile "
                        "moved there (default: the scenario's)")
    p.add_argument("--ring-rpm", type=float, nargs="+", default=[0.0, 2.0, 10.0, 50.0])
    p.add_argument("--dry-cycles", type=int, default=300)
    args = p.parse_args(argv)
    cycle = gas_cycle(args.scenario)
    params = units.parameters(args.scenario, "LinerVaporization")
    gh = 3.6e6
    print("below the dry region (one refreshed cycle), g/h:")
    tops = [None] if args.T_top is None else [T + 273.15 for T in args.T_top]
    for T in tops:
        r = run(cycle, params, T_top=T)
        strokes = ", ".join(f"{s} {v:.3g}" for s, v in zip(STROKES, r["by_stroke"].sum(axis=1) * gh))
        species = ", ".join(f"{n} {v:.3g}" for n, v in zip(r["names"], r["below"] * gh))
        print(f"  liner {r['T'][0] - 273.15:.0f} -> {r['T'][1] - 273.15:.0f} degC: "
              f"{r['below'].sum() * gh:.4g} g/h (dry region {r['dry'].sum() * gh:.3g}); by stroke: "
              f"{strokes}; by species: {species}")
    print(f"dry region against top ring rotation (the scenario's liner, {args.dry_cycles} cycles):")
    for rpm in args.ring_rpm:
        r = run(cycle, params, n_cycles=args.dry_cycles, ring_rpm=rpm)
        h = r["dry_history"] * gh
        print(f"  {rpm:5.1f} rpm: dry region {h[-1]:.4g} g/h (cycle 1 {h[0]:.3g}, cycle "
              f"{len(h) // 2} {h[len(h) // 2 - 1]:.3g}); balance {r['balance']:.2e} kg")


if __name__ == "__main__":
    main()
