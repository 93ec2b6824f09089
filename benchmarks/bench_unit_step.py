"""Cost of one communication step of a unit through FMI (fmpy low-level) against the
same work in-process, measured in one run and reported as ratios.

    python benchmarks/bench_unit_step.py [--steps N]

Three timings per unit, each the best of several repeats:
  physics  - the physics functions called directly (the in-process reference);
  slave    - the slave object's FMI methods called from Python (no binary, no ctypes);
  fmi      - fmpy FMU2Slave: setReal(inputs) + doStep + getReal(outputs) per step.
"""
from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from ringfmu.fmi.build import build
from ringfmu.fmi.catalog import UNITS
from ringfmu.physics import engine_cycle as ec
from ringfmu.physics import kinematics as k

H = 1.0 / 24000.0  # 0.5 deg at 2000 rpm
OMEGA = 2000 * math.pi / 30


def best(fn, steps, repeats=5):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(steps)
        times.append(time.perf_counter() - t0)
    return min(times) / steps


def physics_crank():
    g = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
    state = {"theta": 0.0}

    def run(n):
        for _ in range(n):
            state["theta"] = (state["theta"] + math.degrees(OMEGA * H)) % 720.0
            x, v, a, b = k.piston_motion(g, math.radians(state["theta"]), OMEGA)
            k.cylinder_volume(g, x)
    return run


def physics_cycle():
    g = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
    table = ec.wiebe_cycle(g, ec.WiebeSettings(speed=OMEGA))

    def run(n):
        th = 0.0
        for _ in range(n):
            th = (th + 0.5) % 720.0
            table.state(th)
    return run


def _inputs(name, md):
    return [v.valueReference for v in md.modelVariables if v.causality == "input"]


def fmi_unit(path, workdir):
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=workdir),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    ins = _inputs(path.stem, md)
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    state = {"t": 0.0, "theta": 0.0}

    def run(n):
        for _ in range(n):
            state["theta"] = (state["theta"] + 0.5) % 720.0
            fmu.setReal(ins, [state["theta"] if path.stem == "EngineCycle" else OMEGA])
            fmu.doStep(state["t"], H)
            fmu.getReal(outs)
            state["t"] += H
    return run, fmu


def slave_unit(name):
    cls = UNITS[name]
    s = cls(instance_name="bench", resources=".")
    s.setup_experiment(0.0)
    s.enter_initialization_mode()
    s.exit_initialization_mode()
    ins = [i for i, v in enumerate(cls.interface) if v.causality == "input"]
    outs = [i for i, v in enumerate(cls.interface) if v.causality == "output" and v.type is float]
    state = {"t": 0.0, "theta": 0.0}

    def run(n):
        for _ in range(n):
            state["theta"] = (state["theta"] + 0.5) % 720.0
            s.set_real(ins, [state["theta"] if name == "EngineCycle" else OMEGA])
            s.do_step(state["t"], H)
            s.get_real(outs)
            state["t"] += H
    return run


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=5000)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        paths = build(Path(tmp) / "fmus")
        print(f"{'unit':16s} {'physics':>10s} {'slave':>10s} {'fmi':>10s}  fmi/physics  fmi/slave")
        for path, phys in zip(paths, (physics_crank(), physics_cycle())):
            fmi_run, fmu = fmi_unit(path, str(Path(tmp) / path.stem))
            t_phys = best(phys, args.steps)
            t_slave = best(slave_unit(path.stem), args.steps)
            t_fmi = best(fmi_run, args.steps)
            fmu.terminate()
            fmu.freeInstance()
            print(f"{path.stem:16s} {t_phys * 1e6:8.2f}us {t_slave * 1e6:8.2f}us {t_fmi * 1e6:8.2f}us"
                  f"  {t_fmi / t_phys:10.2f}x {t_fmi / t_slave:9.2f}x")


if __name__ == "__main__":
    main()
