"""The build is atomic and heals itself: two first runs at once, a truncated FMU."""
import subprocess
import sys
import zipfile

from ringfmu.fmi.build import ensure_built, is_current


def test_a_truncated_fmu_is_rebuilt(tmp_path):
    (path,) = ensure_built(tmp_path, ["CrankKinematics"]).values()
    path.write_bytes(path.read_bytes()[:5000])  # what a killed build leaves
    assert not is_current(path)
    ensure_built(tmp_path, ["CrankKinematics"])
    assert is_current(path) and zipfile.ZipFile(path).testzip() is None


def test_two_first_runs_at_once_both_get_whole_fmus(tmp_path):
    code = f"from ringfmu.fmi.build import ensure_built; ensure_built({str(tmp_path)!r})"
    procs = [subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE) for _ in range(2)]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err.decode()[-2000:]
    for fmu in tmp_path.glob("*.fmu"):
        assert zipfile.ZipFile(fmu).testzip() is None
    assert not list(tmp_path.glob(".*.tmp"))  # nothing half-written left behind
