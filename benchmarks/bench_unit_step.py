"""Cost of one communication step (0.5 deg at 2000 rpm) of each unit through FMI (fmpy
low-level API) against the same work in-process, measured in one run, as ratios.

    python benchmarks/bench_unit_step.py [--steps N]

Per unit, each the best of several repeats:
  physics  - the physics functions called directly (the in-process reference);
  slave    - the slave object's FMI methods called from Python (no binary, no ctypes);
  fmi      - fmpy FMU2Slave: setReal(driven inputs) + doStep + getReal(all Real outputs).
"""
from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from ringfmu.fmi.build import build
from ringfmu.fmi.catalog import UNITS
from ringfmu.physics import engine_cycle as ec
from ringfmu.physics import gas_network as gn
from ringfmu.physics import kinematics as k

STEP_DEG = 0.5
OMEGA = 2000 * math.pi / 30
H = math.radians(STEP_DEG) / OMEGA
GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
TABLE = ec.wiebe_cycle(GEOM, ec.WiebeSettings(speed=OMEGA, p_intake=2.2e5, p_exhaust=2.4e5))


def theta(i):
    return (i * STEP_DEG) % 720.0


#: unit -> input name -> value at step i
DRIVERS = {
    "CrankKinematics": {"omega": lambda i: OMEGA},
    "EngineCycle": {"theta": theta},
    "GasNetwork": {"p_cyl": lambda i: TABLE.state(theta(i))[0],
                   "T_cyl": lambda i: TABLE.state(theta(i))[1]},
    "RingLinerLubrication": {"x_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[0],
                             "v_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[1],
                             "F_radial1": lambda i: 300.0 + 2.5e-3 * TABLE.state(theta(i))[0],
                             "p_above1": lambda i: TABLE.state(theta(i))[0]},
    "OilTransport": {"p_crown": lambda i: TABLE.state(theta(i))[0], "p_land2": lambda i: 5e5,
                     "mdot_gap1": lambda i: land_gap_flow(i),
                     "mdot_supply": lambda i: 2e-6,
                     "a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]},
    # the third land under the second land's pressure: gas down the second ring gap
    "ThirdLand": {"p_land2": lambda i: TABLE.state(theta(i))[0], "p_land3": lambda i: 5e5,
                  "mdot_gap2": lambda i: land_gap_flow(i), "mdot_supply": lambda i: 2e-6,
                  "a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]},
    "LinerVaporization": {"p_cyl": lambda i: TABLE.state(theta(i))[0],
                          "T_gas": lambda i: TABLE.state(theta(i))[1],
                          "w_gas": lambda i: 16.0,
                          "x_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[0]},
    "RingDynamics": {"p_above1": lambda i: TABLE.state(theta(i))[0],
                     "p_behind1": lambda i: TABLE.state(theta(i))[0],
                     "a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]},
    "CrownLand": {"p_crown": lambda i: TABLE.state(theta(i))[0],
                  "mdot_topland": lambda i: land_gap_flow(i), "mdot_gap1": lambda i: land_gap_flow(i),
                  "mdot_up_scrape": lambda i: 2e-6,
                  "a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]},
    # groove 2 fed by the second land, the ring crossing it each half cycle, gas out of it
    "SecondGroove": {"a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2],
                     "lift2": lambda i: groove_lift(i), "mdot_lower2": lambda i: 1e-5,
                     "mdot_from_land2": lambda i: 2e-6},
    # groove 1: the crown land's blow-down in, the top ring as the second, gas out under it
    "FirstGroove": {"a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2],
                    "lift1": lambda i: 0.20e-3 / 0.30e-3 * groove_lift(i),
                    "mdot_lower1": lambda i: 1e-5, "mdot_from_land1": lambda i: 2e-6},
    # groove 3: the third land's oil in, the oil ring as the second, gas out of the drain
    "ThirdGroove": {"a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2],
                    "lift3": lambda i: groove_lift(i), "mdot_drain": lambda i: 1e-5,
                    "mdot_from_land3": lambda i: 2e-6},
    "Crankshaft": {"p_cyl": lambda i: TABLE.state(theta(i))[0],
                   "v_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[1],
                   "P_fric1": lambda i: 200.0},
    "PistonSecondaryMotion": {"p_cyl": lambda i: TABLE.state(theta(i))[0],
                              "a_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2],
                              "v_p": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[1],
                              "beta_rod": lambda i: k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[3]},
}


def land_gap_flow(i):
    """Top-ring gap flow onto a 5 bar second land (orifice, as GasNetwork's gap)."""
    from ringfmu.physics import orifice

    return float(orifice.mass_flow(0.65 * 0.45e-3 * 0.35e-3, TABLE.state(theta(i))[0], 500.0,
                                   5e5, 460.0))


def groove_lift(i):
    """The ring on its upper flank (0.30 mm) around each TDC, else on its lower, crossing
    its groove in some 10 deg."""
    return 0.15e-3 * (1.0 + math.tanh((math.cos(math.radians(2.0 * theta(i))) - 0.5) / 0.1))


def initialized(name, **params):
    """A unit's slave object, initialized with its defaults (and ``params``)."""
    slave = UNITS[name](instance_name="bench", resources=".")
    slave.setup_experiment(0.0)
    slave.enter_initialization_mode()
    for key, value in params.items():
        setattr(slave, key, value)
    slave.exit_initialization_mode()
    return slave


def best(fn, steps, repeats=3):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(steps)
        times.append(time.perf_counter() - t0)
    return min(times) / steps


def physics_run(name):
    """The unit's work per step, calling ringfmu.physics directly."""
    if name == "CrankKinematics":
        state = [0.0]

        def run(n):
            for _ in range(n):
                state[0] = (state[0] + math.degrees(OMEGA * H)) % 720.0
                x, v, a, b = k.piston_motion(GEOM, math.radians(state[0]), OMEGA)
                k.cylinder_volume(GEOM, x)
        return run
    if name == "EngineCycle":
        def run(n):
            for i in range(n):
                TABLE.state(theta(i))
        return run
    if name == "RingDynamics":
        return ring_physics_run()
    if name == "RingLinerLubrication":
        return lubrication_physics_run()
    if name in ("OilTransport", "ThirdLand"):
        return land_oil_physics_run(name)
    if name == "LinerVaporization":
        return vapor_physics_run()
    if name == "CrownLand":
        return crown_physics_run()
    if name == "Crankshaft":
        return crankshaft_physics_run()
    if name in ("FirstGroove", "SecondGroove", "ThirdGroove"):
        return groove_physics_run(name)
    if name == "PistonSecondaryMotion":
        return piston_physics_run()
    slave = initialized("GasNetwork")
    net, t_land = slave.net, slave._t_land()
    st = [slave.state, TABLE.state(0.0)[0]]
    clock = [0]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1  # the same crank angles as the FMU's run
            p, T = TABLE.state(theta(i))[:2]
            bc = gn.Boundary(st[1], p, T, 1e5, t_land, np.zeros(3), np.zeros(3))
            st[0] = net.step(st[0], H, bc)
            net.pressures(st[0].m, t_land)
            net.flows(st[0].m, bc)
            st[1] = p
    return run


def stepper(set_real, do_step, get_real, ins, outs, drivers):
    """A loop of n communication steps: set the driven inputs, step, get the outputs."""
    clock = [0]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            set_real(ins, [f(i) for f in drivers.values()])
            do_step((i - 1) * H, H)
            get_real(outs)
    return run


def ring_physics_run():
    """Axial motion, twist and map lookup of three rings, called directly."""
    from ringfmu.physics import ring_axial as ra

    slave = initialized("RingDynamics")
    states = [ra.AxialState() for _ in range(3)]
    clock = [0]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1  # the same crank angles as the FMU's run
            p = TABLE.state(theta(i))[0]
            a = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]
            for j, sec in enumerate(slave.sections):
                loads = ra.Loads(p if j == 0 else 1e5, 1e5, p if j == 0 else 1e5, a, 0.0)
                seated = states[j].seat != ra.FREE  # as the slave: a seated ring's flank reacts
                th, _ = ra.twist(sec, loads, abs(ra.axial_force(sec, loads)) if seated else 0.0)
                states[j] = ra.advance(sec, states[j], H, loads, th)
                gas = ra.radial_load(sec, loads) - sec.tension_load
                loads_map, table = slave.maps[j]
                [np.interp(gas, loads_map, table[:, c]) for c in range(4)]
    return run


def lubrication_physics_run():
    """The liner-film step of the three rings, called directly with the unit's defaults."""
    from ringfmu.physics import liner_oil

    slave = initialized("RingLinerLubrication")
    st = [slave.film, k.piston_motion(GEOM, 0.0, OMEGA)[0]]
    clock = [0]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            x = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[0]
            p = TABLE.state(theta(i))[0]
            loads = np.array([300.0 + 2.5e-3 * p, 300.0, 300.0])
            st[0], _ = liner_oil.step(slave.liner, slave.rings, st[0], slave.surfaces, slave.oil,
                                      st[1], x, H, loads, np.array([p, 1e5, 1e5]), np.full(3, 1e5),
                                      np.array([300.0, 300.0, 300.0]), np.zeros(3))
            st[1] = x
    return run


def land_oil_physics_run(name="OilTransport"):
    """Gas field (hybrid with the predictor on the second land, pressure-driven on the
    third) and film step of the unit's land, called directly."""
    from ringfmu.physics import hybrid_flow, land_oil

    slave = initialized(name)
    st = [slave.film]
    clock = [0]
    x = lambda phi: phi / 360.0 * slave.land.circumference
    upper = 0.0 if name == "OilTransport" else 120.0  # the upper ring's gap

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            flows = hybrid_flow.LandFlows(land_gap_flow(i), 0.0, 0.0, 0.0, TABLE.state(theta(i))[0],
                                          5e5, 450.0)
            a = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]
            drive, _ = hybrid_flow.drive_for(slave.land, slave.weights, slave.predictor, flows,
                                             slave.oil, 460.0, a, 2e-6, x(240.0), x(upper),
                                             x(upper + 120.0), slave._widths(), 1.0,
                                             upper_flank=slave.role.upper_flank)
            st[0] = land_oil.step(slave.land, st[0], drive, H)
    return run


def vapor_physics_run():
    """The liner evaporation step with the unit's defaults, called directly."""
    from ringfmu.physics import liner_vapor as lv

    slave = initialized("LinerVaporization")
    st = [slave.state, 0.0]
    clock = [0]
    h_below = np.full(slave.liner.z.size, 5e-6)

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            x = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[0]
            st[0] = lv.vapor_step(slave.liner, st[0], slave.species_data, slave.fresh, h_below, 1e-6,
                                  st[1], x, 0.018, 0.0, 12.0, 900.0, TABLE.state(theta(i))[0], H)
            st[1] = x
    return run


def crown_physics_run():
    """The crown land's film step with the unit's defaults, called directly."""
    from ringfmu.physics import crown_land as cl

    slave = initialized("CrownLand")
    st = [slave.state]
    clock = [0]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            a = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)[2]
            gap = land_gap_flow(i)
            drive = cl.CrownDrive(a, gap, gap, TABLE.state(theta(i))[0], 520.0, 2e-6)
            st[0] = cl.step(slave.land, st[0], drive, H)
    return run


def groove_physics_run(name):
    """A groove's step with the unit's defaults and drive (DRIVERS), called directly."""
    from ringfmu.physics import groove_oil as go

    slave = initialized(name)
    st = [slave.state]
    clock = [0]
    drivers = DRIVERS[name]

    def run(n):
        for _ in range(n):
            i = clock[0] = clock[0] + 1
            values = tuple(drivers[v](i) if v in drivers else getattr(slave, v)
                           for v in slave._drive_inputs)
            st[0] = go.step(slave.groove, st[0], slave._drive(values), H)
    return run


def crankshaft_physics_run():
    from ringfmu.physics import crankshaft as cs

    s = initialized("Crankshaft")
    w = [s.omega_ref]

    def run(n):
        for i in range(n):
            p = TABLE.state(theta(i))[0]
            v = k.piston_motion(GEOM, math.radians(theta(i)), w[0])[1]
            torque = cs.gas_torque(p, s.p_case, s.bore, v, w[0]) - cs.friction_torque(200.0, w[0])
            w[0] = cs.step_speed(w[0], H, s.inertia, torque, s.T_load0, s.gain, s.omega_ref)
    return run


def piston_physics_run():
    from ringfmu.physics import piston_motion as pm

    s = initialized("PistonSecondaryMotion")
    st = [pm.State()]

    def run(n):
        for i in range(n):
            x, v, a, b = k.piston_motion(GEOM, math.radians(theta(i)), OMEGA)
            loads = pm.Loads(TABLE.state(theta(i))[0], s.p_case, float(a), float(v), float(b))
            st[0] = pm.advance(s._skirt, st[0], loads, H, s.dt_max)[0]
    return run


def map_init_time():
    """Seconds to build the conformability maps of the default RingDynamics."""
    t0 = time.perf_counter()
    initialized("RingDynamics", dist_amp1=10e-6)
    return time.perf_counter() - t0


def fmi_run(path, workdir):
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=workdir),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    by_name = {v.name: v.valueReference for v in md.modelVariables}
    drivers = DRIVERS[path.stem]
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return stepper(fmu.setReal, fmu.doStep, fmu.getReal, [by_name[n] for n in drivers], outs,
                   drivers), fmu


def slave_run(name):
    cls = UNITS[name]
    s = initialized(name)
    by_name = {v.name: i for i, v in enumerate(cls.interface)}
    drivers = DRIVERS[name]
    outs = [i for i, v in enumerate(cls.interface) if v.causality == "output" and v.type is float]
    return stepper(s.set_real, s.do_step, s.get_real, [by_name[n] for n in drivers], outs, drivers)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--units", nargs="*", default=None, help="only these units (default: all)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        paths = build(Path(tmp) / "fmus")
        print(f"one communication step of {STEP_DEG} deg at 2000 rpm, best of 3 x {args.steps} steps")
        print(f"{'unit':16s} {'physics':>10s} {'slave':>10s} {'fmi':>10s}  fmi/physics  fmi/slave")
        for path in (p for p in paths if not args.units or p.stem in args.units):
            run, fmu = fmi_run(path, str(Path(tmp) / path.stem))
            n = {"GasNetwork": max(args.steps // 10, 50), "RingDynamics": max(args.steps // 10, 50),
                 "RingLinerLubrication": max(args.steps // 50, 20),
                 "OilTransport": max(args.steps // 10, 50),
                 "ThirdLand": max(args.steps // 10, 50)}.get(path.stem, args.steps)
            t_phys = best(physics_run(path.stem), n)
            t_slave = best(slave_run(path.stem), n)
            t_fmi = best(run, n)
            fmu.terminate()
            fmu.freeInstance()
            print(f"{path.stem:16s} {t_phys * 1e6:8.1f}us {t_slave * 1e6:8.1f}us {t_fmi * 1e6:8.1f}us"
                  f"  {t_fmi / t_phys:10.2f}x {t_fmi / t_slave:9.2f}x")
        if not args.units or "RingDynamics" in args.units:
            print(f"RingDynamics conformability maps (3 rings, 18 load levels): {map_init_time():.2f} s")


if __name__ == "__main__":
    main()
