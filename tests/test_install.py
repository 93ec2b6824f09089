"""A non-editable install (``pip install .``) finds its models and scenarios and builds."""
import subprocess
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_a_wheel_install_builds_the_fmus_and_the_ssp(tmp_path):
    env = tmp_path / "venv"
    venv.create(env, system_site_packages=True, with_pip=True)  # the dependencies of this one
    py = env / "bin" / "python"
    subprocess.run([py, "-m", "pip", "install", "-q", "--no-deps", str(ROOT)], check=True,
                   capture_output=True, cwd=tmp_path)
    where = subprocess.run([py, "-c", "import ringfmu; print(ringfmu.__file__); print(ringfmu.MODELS)"],
                           check=True, capture_output=True, text=True, cwd=tmp_path).stdout.split()
    assert where[0].startswith(str(env)) and where[1].startswith(str(env))
    out = subprocess.run([env / "bin" / "ringfmu", "build", "--dest", str(tmp_path / "fmus")],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "fmus" / "OilTransport.fmu").is_file()
    assert (tmp_path / "fmus" / "RingPack.ssp").is_file()
