"""Oil on the second land over many cycles, to equilibrium (seed 000 §4.3, Fig. 20-22).

    python -m ringfmu.studies.land_oil [--scenario S] [--positive] [--offsets 2 5 10 ...]

1. One engine cycle of the land's gas boundary (gap and flank flows, pressures) is taken
   from the co-simulation of CrankKinematics, EngineCycle, GasNetwork and RingDynamics
   through FMI (second of two cycles).  ``--positive`` widens the second ring's end gap so
   that the second land vents and gas never flows back through the top ring gap, the
   situation of seed 000's large-bore natural gas engine.
2. The oil physics of the OilTransport unit (the same functions) replays that periodic
   cycle in-process until the land's oil mass is steady, once per oil source position,
   on the scenario's land (section, grid, gap positions and widths, oil: the
   OilTransport parameters the scenario gives).
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from tqdm import tqdm

from .. import MODELS, SCENARIOS
from ..fmi.slaves.oil_transport import WEIGHTS
from ..master import cosim
from ..system import scenario as sc
from ..physics import hybrid_flow, land_oil, oil as oil_props
from ..physics.flow_predictor import FlowPredictor
from ..physics.land_gas import CrossSection
from . import units

GAS_UNITS = ("CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics")
DEFAULT_SCENARIO = SCENARIOS / "isuzu_4jj1_2000rpm.toml"


def boundary_cycle(path=DEFAULT_SCENARIO, positive=False, step_deg=1.0, fmu_dir="fmus"):
    """The land's gas boundary over the last of two cycles, through FMI."""
    s = sc.load_built(path, fmu_dir)
    s = s.subsystem(GAS_UNITS, step_deg=step_deg)
    if positive:
        s.start_values["GasNetwork"] = dict(s.start_values["GasNetwork"], end_gap2=2.0e-3)
    cols = cosim.run(s, fmu_dir=fmu_dir, cycles=2, progress=False)["columns"]
    n = int(round(720.0 / step_deg))
    last = slice(-n - 1, -1)
    g = lambda name: np.asarray(cols[f"GasNetwork.{name}"])[last]
    return dict(h=math.radians(step_deg) / s.speed, a_p=np.asarray(cols["CrankKinematics.a_p"])[last],
                mdot_in=g("mdot_gap1"), mdot_out=g("mdot_gap2"), mdot_top=g("mdot_lower1"),
                mdot_bottom=g("mdot_upper2"), p_in=g("p_crown"), p_land=g("p_land2"),
                T_gas=g("T_gas_land2"), lift2=np.asarray(cols["RingDynamics.lift2"])[last],
                theta=np.asarray(cols["CrankKinematics.theta"])[last])


def land_drives(cycle, params, phi_supply, supply, every=1, predictor=True):
    """The scenario's land and what moves its oil over each step of the recorded cycle
    (means over ``every`` of its samples, as the master hands them to a slow unit).

    ``params``: the OilTransport unit's parameters and inputs as the scenario sets them
    (:func:`..studies.units.parameters`): the land's section and grid, the top ring's
    running gap, the second ring's clearance, the oil, the gap positions; the supply
    [kg/s] enters at ``phi_supply`` [deg].  Returns (land, drives, steps the trained
    flow field was used in, oil)."""
    p = params
    section = CrossSection(p["h_land2"], p["c_land2"], p["chamfer_top"], p["chamfer_bottom"])
    C = math.pi * p["bore"]
    widths = (p["gap_width1"], p["gap_width2"], p["streak_width"])
    land = land_oil.Land(C, section, land_oil.land_cells(p["nx"], C, widths), int(p["ny"]))
    weights = land_oil.row_weights(land)
    pred = FlowPredictor(MODELS / WEIGHTS) if predictor else None
    oil = oil_props.from_viscosity_grades(p["nu40"], p["nu100"], p["rho40"], p["alpha0"])
    x = lambda phi: phi / 360.0 * land.circumference
    drives, used = [], 0
    for k in range(0, len(cycle["a_p"]), every):
        mean = lambda name: float(np.mean(cycle[name][k:k + every]))
        flows = hybrid_flow.LandFlows(*(mean(n) for n in (
            "mdot_in", "mdot_out", "mdot_top", "mdot_bottom", "p_in", "p_land", "T_gas")))
        d, u = hybrid_flow.drive_for(land, weights, pred, flows, oil, p["T_oil"], mean("a_p"),
                                     supply, x(phi_supply), x(p["phi_gap1"]), x(p["phi_gap2"]),
                                     widths, 1.0 - mean("lift2") / p["clearance2"],
                                     streak_mass=supply)
        drives.append(d)
        used += u
    return land, drives, used, oil


def equilibrium(cycle, params, phi_supply, supply=7.2e-3 / 3600, max_cycles=4000, tol=5e-3,
                predictor=True):
    """Replay the periodic cycle until the oil mass changes by < tol over 10 % of the run.

    ``params``, ``phi_supply``, ``supply``: as :func:`land_drives`.  Returns per-cycle
    arrays (oil mass, LOC, release [kg]) and the final film.
    """
    p = params
    land, drives, used, oil = land_drives(cycle, params, phi_supply, supply, predictor=predictor)
    state = land_oil.initial_state(land, 0.0)
    hist = {"m_oil": [], "loc": [], "release": []}
    rho = oil.rho0
    bar = tqdm(range(max_cycles), desc=f"source {phi_supply - p['phi_gap1']:+.0f} deg", leave=False)
    for n in bar:
        loc0, rel0 = state.loc, state.released_gap + state.released_groove
        for d in drives:
            state = land_oil.step(land, state, d, cycle["h"])
        hist["m_oil"].append(land_oil.volume(land, state) * rho)
        hist["loc"].append((state.loc - loc0) * rho)
        hist["release"].append((state.released_gap + state.released_groove - rel0) * rho)
        m = hist["m_oil"]
        if n >= 50 and abs(m[-1] - m[int(0.9 * n)]) <= tol * m[-1]:
            break
    out = {k: np.array(v) for k, v in hist.items()}
    out.update(state=state, land=land, predictor_steps=used, steps=len(drives),
               balance=land_oil.balance(land, state) * rho)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default=str(DEFAULT_SCENARIO))
    p.add_argument("--positive", action="store_true", help="vent the second land (no reverse flow)")
    p.add_argument("--offsets", type=float, nargs="+", default=[3.0, 6.0, 10.0, 20.0, 45.0, 90.0],
                   help="oil source position downstream of the top ring gap [deg]")
    p.add_argument("--supply", type=float, default=7.2, help="oil supply [g/h]")
    p.add_argument("--max-cycles", type=int, default=4000)
    p.add_argument("--out", default="results/land_oil")
    args = p.parse_args(argv)
    cycle = boundary_cycle(args.scenario, positive=args.positive)
    params = units.parameters(args.scenario, "OilTransport")
    cyc_s = cycle["h"] * len(cycle["a_p"])
    reverse = float((cycle["mdot_in"] < 0).mean() * 720.0)
    print(f"gas cycle: reverse flow through the top ring gap over {reverse:.0f} deg; "
          f"blow-by through gap 1 {cycle['mdot_in'].mean() * 3600e3:.1f} g/h")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for off in args.offsets:
        r = equilibrium(cycle, params, params["phi_gap1"] + off, supply=args.supply * 1e-3 / 3600,
                        max_cycles=args.max_cycles)
        n = len(r["m_oil"])
        to_gh = 3600e3 / cyc_s
        out_rate = (r["loc"] + r["release"]) * to_gh
        settled = int(np.argmax(out_rate >= 0.95 * args.supply)) + 1 if out_rate.max() >= 0.95 * args.supply else -1
        rows.append((off, n, settled, r["m_oil"][-1] * 1e6, r["loc"][-1] * to_gh, r["release"][-1] * to_gh,
                     r["m_oil"][-1] / (args.supply * 1e-3 / 3600), r["predictor_steps"] / r["steps"],
                     r["balance"]))
        print("  history (every 100 cycles) m_oil mg:", np.round(r["m_oil"][99::100] * 1e6, 4).tolist(),
              " LOC g/h:", np.round(r["loc"][99::100] * to_gh, 4).tolist(), flush=True)
        np.savez(out / f"source_{off:g}.npz", h=r["state"].h, **{k: r[k] for k in ("m_oil", "loc", "release")})
    print("offset_deg cycles cycles_to_95% m_oil_mg LOC_g/h release_g/h residence_s predictor_share balance_kg")
    for row in rows:
        print("{:8.1f} {:6d} {:6d} {:9.4g} {:10.4g} {:9.4g} {:9.4g} {:6.2f} {:9.2e}".format(*row))
    return rows


if __name__ == "__main__":
    main()
