"""A built FMU runs in a Python host where neither ringfmu nor pythonfmu can be imported."""
import subprocess
import sys
import textwrap

from ringfmu.fmi.catalog import UNITS

SCRIPT = textwrap.dedent("""
    import sys
    from importlib.machinery import PathFinder
    class Block:  # refuse the installed packages: only the FMU's resources may serve
        def find_spec(self, name, path=None, target=None):
            top = name.split(".")[0]
            if top == "ringfmu":
                raise ImportError(f"{name} is blocked in this test")
            if top == "pythonfmu":
                spec = PathFinder.find_spec(name, path)
                if spec is None or "/resources/" not in (spec.origin or ""):
                    raise ImportError(f"{name} outside an FMU's resources is blocked")
                return spec
    sys.meta_path.insert(0, Block())
    from fmpy import simulate_fmu
    for name in sys.argv[2:]:
        r = simulate_fmu(f"{sys.argv[1]}/{name}.fmu", stop_time=0.01, output_interval=1e-3)
        print(name, len(r))
    assert "ringfmu" not in sys.modules
""")


def test_units_run_without_ringfmu_or_pythonfmu_installed(fmu_dir):
    proc = subprocess.run([sys.executable, "-c", SCRIPT, str(fmu_dir), *sorted(UNITS)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [x for n in sorted(UNITS) for x in (n, "11")]
