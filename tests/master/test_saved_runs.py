"""A saved run belongs to its scenario and FMUs, and is read as data only."""
import pickle
from pathlib import Path

import pytest

from ringfmu.cli import main
from ringfmu.master import cosim
from ringfmu.system import scenario

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "isuzu_4jj1_2000rpm.toml"
UNITS = ["CrankKinematics", "EngineCycle"]


def _sc(path, fmu_dir):
    return scenario.load(path, fmu_dir).subsystem(UNITS, step_deg=4.0)


@pytest.fixture
def saved(fmu_dir, tmp_path):
    path = tmp_path / "run.state"
    cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=1, progress=False, save=path)
    return path


def test_resuming_against_an_edited_scenario_is_refused(fmu_dir, tmp_path, saved):
    edited = tmp_path / "edited.toml"
    edited.write_text(DEFAULT.read_text().replace('p_max_target = "145 bar"', 'p_max_target = "150 bar"'))
    with pytest.raises(ValueError, match=r"run.state was saved from isuzu_4jj1_2000rpm.toml with other"):
        cosim.run(_sc(edited, fmu_dir), fmu_dir=fmu_dir, cycles=2, progress=False, resume=saved)
    with pytest.raises(ValueError, match="other scenario contents, step"):  # another step
        cosim.run(_sc(DEFAULT, fmu_dir).subsystem(UNITS, step_deg=2.0), fmu_dir=fmu_dir, cycles=2,
                  progress=False, resume=saved)
    res = cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=2, progress=False, resume=saved)
    assert len(res["cycles"]) == 2


def test_resuming_to_no_more_cycles_says_there_is_nothing_to_do(fmu_dir, saved):
    with pytest.raises(ValueError, match="holds 1 cycles already: nothing to do for 1 cycles"):
        cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=1, progress=False, resume=saved)


def test_a_crafted_or_corrupt_save_file_is_refused_and_runs_nothing(fmu_dir, tmp_path, saved):
    target = tmp_path / "pwned"

    class Exploit:
        def __reduce__(self):
            return (open, (str(target), "w"))

    crafted = tmp_path / "crafted.state"
    crafted.write_bytes(pickle.dumps({"format": 1, "x": Exploit()}))
    with pytest.raises(ValueError, match="crafted.state is not a saved ringfmu run: they name"):
        cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=2, progress=False, resume=crafted)
    assert not target.exists()
    torn = tmp_path / "torn.state"
    torn.write_bytes(saved.read_bytes()[:1000])
    with pytest.raises(ValueError, match="torn.state is not a saved ringfmu run: they cannot be read"):
        cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=2, progress=False, resume=torn)


def test_the_command_line_says_it_in_one_line(fmu_dir, tmp_path, capsys):
    bad = tmp_path / "bad.state"
    bad.write_bytes(b"not a pickle")
    code = main(["--dest", str(fmu_dir), "simulate", str(DEFAULT), "--cycles", "1", "--quiet",
                 "--out", str(tmp_path / "out"), "--resume", str(bad)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "bad.state is not a saved ringfmu run" in err[0]


def test_save_every_keeps_the_run_on_the_way_and_results_come_before_the_state(fmu_dir, tmp_path):
    path = tmp_path / "run.state"
    order = []
    cosim.run(_sc(DEFAULT, fmu_dir), fmu_dir=fmu_dir, cycles=3, progress=False, save=path,
              save_every=1, on_result=lambda r: order.append(("result", path.exists() and
                                                               _cycles(path))))
    assert order == [("result", 2)]  # written after cycle 2, the results before the last save
    assert _cycles(path) == 3


def _cycles(path):
    from ringfmu import datapickle

    return datapickle.loads(path.read_bytes(), classes=(cosim.MasterState,))["master"].cycle


@pytest.mark.slow
def test_ctrl_c_is_one_line_and_keeps_the_run(fmu_dir, tmp_path, terminal_sigint):
    import signal
    import subprocess
    import sys
    import time

    state = tmp_path / "run.state"
    proc = subprocess.Popen([sys.executable, "-m", "ringfmu.cli", "--dest", str(fmu_dir), "simulate",
                             str(DEFAULT), "--cycles", "100000", "--quiet", "--out", str(tmp_path / "out"),
                             "--save", str(state), "--save-every", "1"],
                            stderr=subprocess.PIPE, stdout=subprocess.PIPE, preexec_fn=terminal_sigint)
    deadline = time.time() + 600
    while time.time() < deadline and not state.is_file():  # the first cycle is done
        time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    lines = err.decode().strip().splitlines()
    assert proc.returncode == 130 and len(lines) == 1, lines
    assert "interrupted at cycle" in lines[0] and "Traceback" not in err.decode()
    assert _cycles(state) >= 1
