"""Every documented benchmark command runs (a few steps each), so that none can rot."""
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def _run(script, *args, fmus=None):
    cmd = [sys.executable, str(BENCH / script), *args] + (["--fmus", str(fmus)] if fmus else [])
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=1500)
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout


def test_bench_unit_step_measures_every_unit():
    out = _run("bench_unit_step.py", "--steps", "20")
    for unit in ("CrankKinematics", "GasNetwork", "RingDynamics", "Crankshaft", "LinerVaporization",
                 "ThirdLand", "PistonSecondaryMotion"):
        assert unit in out


def test_bench_libcosim_compares_with_libcosim(fmu_dir):
    assert "libcosim" in _run("bench_libcosim.py", "--steps", "40", fmus=fmu_dir)


@pytest.mark.slow
def test_bench_master_runs(fmu_dir):
    assert _run("bench_master.py", "--cycles", "1", "--long-cycles", "8", fmus=fmu_dir)


@pytest.mark.slow
def test_bench_sweep_runs():
    assert _run("bench_sweep.py", "--n", "1", "--step", "8")


@pytest.mark.slow
def test_bench_land_settle_runs():
    out = _run("bench_land_settle.py", "--step", "4", "--replay-cycles", "3")
    assert "ratio settle / one replayed cycle" in out and "converged True" in out


@pytest.mark.slow
def test_bench_equilibrium_runs(fmu_dir):
    out = _run("bench_equilibrium.py", "--scenario", str(BENCH.parent / "scenarios" /
                                                         "isuzu_4jj1_2000rpm.toml"),
               "--max-cycles", "8", fmus=fmu_dir)
    assert "stepped cycles" in out and "brute force / equilibrium" in out


def test_bench_lifetime_runs(fmu_dir):
    out = _run("bench_lifetime.py", "--hours", "0.05", fmus=fmu_dir)
    assert "ratio engine-hour of rotation / periodic cycle" in out
