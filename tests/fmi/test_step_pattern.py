"""Results do not depend on the host's step pattern: a unit stepped in tiny, large,
irregular steps and a short last one, with its inputs sampled at each communication
point as any Jacobi host does, agrees with regular steps over the same interval."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from ringfmu.physics import kinematics as k

from .host import Host


def _benchmark():
    """benchmarks/bench_unit_step.py: its input drivers of every unit (one set of them)."""
    path = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_unit_step.py"
    spec = importlib.util.spec_from_file_location("bench_unit_step", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_BENCH = _benchmark()
DRIVERS, H_REF = _BENCH.DRIVERS, _BENCH.H

GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
OMEGA = 2000 * math.pi / 30
T_END = 0.03  # a whole revolution: down- and upstroke


def _piston(t):
    x, v = k.piston_motion(GEOM, np.array([OMEGA * t]), OMEGA)[:2]
    return float(x[0]), float(v[0])


def _friction_energy(fmu_path, workdir, steps):
    """Friction energy of the three rings [J] and the largest friction power [W] over the
    steps, the inputs set at each step's start."""
    host = Host(fmu_path, workdir).initialize(n_liner_nodes=300)
    t, energy, peak = 0.0, 0.0, 0.0
    balance0 = host.get("m_balance")
    for h in steps:
        x, v = _piston(t)
        host.set(x_p=x, v_p=v, F_radial1=500.0, F_radial2=300.0, F_radial3=900.0)
        host.fmu.doStep(t, h)
        powers = host.get("P_fric1", "P_fric2", "P_fric3")
        energy += sum(powers) * h
        peak = max(peak, *powers)
        t += h
    drift = host.get("m_balance") - balance0
    host.close()
    return energy, peak, drift


def test_ring_liner_friction_does_not_depend_on_the_step_pattern(fmu_dir, tmp_path):
    """Seed 004 Eq. 9, P = |F U|: 1e-6 s after 1e-3 s once gave 107 kW instead of 46 W,
    because the sliding speed was the distance between two input samples over the
    step.  Tolerance: the friction energy over a revolution within 3 % of 1-deg steps'."""
    regular = np.full(360, T_END / 360)
    rng = np.random.default_rng(1)
    irregular = []
    while sum(irregular) < T_END - 2e-4:
        irregular += [1e-6, float(rng.uniform(2e-5, 2e-4))]
    irregular.append(T_END - sum(irregular))  # a short last step
    path = fmu_dir / "RingLinerLubrication.fmu"
    e_reg, peak_reg, bal_reg = _friction_energy(path, tmp_path / "regular", regular)
    e_irr, peak_irr, bal_irr = _friction_energy(path, tmp_path / "irregular", irregular)
    assert e_reg > 0.0 and abs(e_irr / e_reg - 1.0) < 0.03, (e_reg, e_irr)
    assert peak_irr < 1.5 * peak_reg, (peak_reg, peak_irr)
    for drift in (bal_reg, bal_irr):  # the oil account holds in either pattern
        assert abs(drift) < 1e-15, drift


def _every_unit_run(fmu_path, workdir, drivers, dt_ref, steps):
    """Real outputs at the end of the steps, and their largest magnitudes on the way;
    the inputs are the driver functions of the step count at 0.5 deg (the benchmark's)."""
    host = Host(fmu_path, workdir).initialize()
    outs = [v for v in host.md.modelVariables if v.causality == "output" and v.type == "Real"]
    names = [v.name for v in outs]
    t, peak = 0.0, np.zeros(len(names))
    for h in steps:
        host.set(**{n: float(f(t / dt_ref)) for n, f in drivers.items()})
        host.fmu.doStep(t, h)
        y = np.atleast_1d(host.get(*names))
        assert np.all(np.isfinite(y)), dict(zip(names, y))
        peak = np.maximum(peak, np.abs(y))
        t += h
    end = np.atleast_1d(host.get(*names))
    host.close()
    return outs, end, peak


@pytest.mark.parametrize("name", sorted(DRIVERS))
def test_every_unit_ends_where_regular_steps_end_whatever_the_pattern(fmu_dir, tmp_path, name):
    """60 deg at 2000 rpm in 0.5 deg steps, against 1e-6 s steps between random ones of
    0.1 to 1.5 deg, one to fill and a last one of 0.5 deg: every output at the end within
    5 % of its largest magnitude in the regular run (the irregular pattern's coarser steps
    integrate less accurately), and no output beyond twice that on the way, but the mass flows [kg/s]
    a unit hands on: what moved between two input samples is reported over the step
    that follows, so that the receiving unit gets exactly that mass (their totals, the
    m_ outputs, are held to the 5 %); a 1e-6 s step after a long one shows it as a brief
    high rate.  (m_balance, a constant, is compared in the lubrication test above.)"""
    regular = [H_REF] * 120
    rng = np.random.default_rng(2)
    irregular = []
    while sum(irregular) < 115.9 * H_REF:
        irregular += [1e-6, float(rng.uniform(0.2 * H_REF, 3.0 * H_REF))]
    # the last step as the regular one's: a host samples the inputs at a step's start, so
    # both end on inputs of the same instant (a film is a local value: the lubrication's
    # streak film changes 0.17 um per 0.46 mm of travel there)
    irregular += [119 * H_REF - sum(irregular), H_REF]
    path = fmu_dir / f"{name}.fmu"
    outs, end_reg, peak_reg = _every_unit_run(path, tmp_path / "regular", DRIVERS[name], H_REF, regular)
    _, end_irr, peak_irr = _every_unit_run(path, tmp_path / "irregular", DRIVERS[name], H_REF, irregular)
    for j, var in enumerate(outs):
        if var.name == "m_balance":
            continue
        scale = peak_reg[j] or 1.0
        assert abs(end_irr[j] - end_reg[j]) <= 0.05 * scale, (var.name, end_reg[j], end_irr[j])
        if var.unit != "kg/s":
            assert peak_irr[j] <= 2.0 * scale, (var.name, peak_reg[j], peak_irr[j])
