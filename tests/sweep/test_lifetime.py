"""LOC over time along the gaps' rotation (sweep.lifetime): the map is exact at the
sweep's rows and periodic, a frozen or a rigid rotation keeps its arrangement's LOC, and
an incommensurate one averages to the random-rotation mean (the torus's)."""
import json
import math

import numpy as np
import pytest

from ringfmu import cli, datapickle
from ringfmu.sweep import arrangements, lifetime

SCENARIO = "scenarios/isuzu_4jj1_2000rpm.toml"
BASE = {"vaporization": 2e-4, "vaporization_range": (1e-4, 3e-4)}


def _loc(d2, d3):
    """A smooth periodic LOC map [kg/s] with its largest value at d3 = d2 (aligned gaps)."""
    r2, r3 = np.radians(d2), np.radians(d3)
    return 1e-4 * (1.0 + 0.5 * np.cos(r2) * np.cos(r3)), 1e-5 * (1.0 + np.cos(r3 - r2))


def _rows(phi1=30.0):
    rows = []
    for a in arrangements.grid(phi1, 10.0):
        up, rev = _loc(a.phi2 - a.phi1, a.phi3 - a.phi1)
        rows.append({"key": a.key, "phi1": a.phi1, "phi2": a.phi2, "phi3": a.phi3,
                     "up_scraping": float(up), "reverse_flow": float(rev)})
    return rows


@pytest.fixture(scope="module")
def loc_map():
    return lifetime.LocMap.from_rows(_rows(), BASE)


def test_a_frozen_or_a_rigid_rotation_keeps_the_sweep_s_value_of_its_arrangement(loc_map):
    row = _rows()[500]
    phi0 = (row["phi1"], row["phi2"], row["phi3"])
    for rpm in ((0.0, 0.0, 0.0), (3.0, 3.0, 3.0)):  # all rings together: the same arrangement
        life = lifetime.follow(loc_map, phi0, rpm, hours=0.5)
        for m in lifetime.MECHANISMS:
            np.testing.assert_allclose(life.loc[m], row[m], rtol=1e-9, atol=0.0)


def test_the_map_is_periodic_and_linear_between_the_rows(loc_map):
    f = loc_map.interpolants["up_scraping"]
    np.testing.assert_allclose(f(359.999, 50.0), f(0.001, 50.0), rtol=1e-5)
    np.testing.assert_allclose(f(100.0, 359.999), f(100.0, 0.001), rtol=1e-5)
    # halfway between two grid rows on a grid line: their mean
    np.testing.assert_allclose(f(105.0, 200.0), 0.5 * (_loc(100.0, 200.0)[0] + _loc(110.0, 200.0)[0]),
                               rtol=1e-12)


def test_an_incommensurate_rotation_averages_to_the_random_rotation_mean(loc_map):
    """Gaps turning at 1 and sqrt 2 rpm against the top ring's rest: the relative angles
    fill the torus (an irrational winding), so the time average tends to the map's mean
    over every arrangement alike, the random rotation's (seed 000 §4.4)."""
    life = lifetime.follow(loc_map, (30.0, 40.0, 50.0), (0.0, 1.0, math.sqrt(2.0)), hours=40.0,
                           max_step=2.0)
    random = loc_map.random_average()
    # the interpolant's torus mean is the function's (1e-4 and 1e-5) to the grid's error
    assert random["up_scraping"] == pytest.approx(1e-4, rel=2e-3)
    assert random["reverse_flow"] == pytest.approx(1e-5, rel=2e-3)
    for m in lifetime.MECHANISMS:
        assert np.mean(life.loc[m]) == pytest.approx(random[m], rel=1e-2)
    table = lifetime.summary(life, loc_map, near=4.0)
    share = next(v for k, v in table[0].items() if k.startswith("share"))
    # two bands 8 deg wide of 360 in d3 - d2 and in d3: about 2 x 8 / 360 of the time
    assert share == pytest.approx(2 * 8.0 / 360.0, rel=0.1)


def test_the_instants_resolve_every_pair_of_gaps():
    """No relative angle moves more than max_step between instants, the oil ring's from
    the second ring's too (counter-turning at 1 and -1 rpm: 12 deg/s apart)."""
    t = lifetime.instants((0.0, 1.0, -1.0), hours=0.1, max_step=0.5)
    assert 12.0 * (t[1] - t[0]) <= 0.5 < 12.0 * (t[1] - t[0]) * 1.001


def test_too_many_instants_and_no_hours_are_one_line_each(loc_map):
    with pytest.raises(ValueError, match="--hours 0: valid > 0"):
        lifetime.follow(loc_map, (0.0, 0.0, 0.0), (0.0, 1.0, 2.0), hours=0.0)
    with pytest.raises(ValueError, match="instants at --max-step 0.5 deg; valid: at most"):
        lifetime.follow(loc_map, (0.0, 0.0, 0.0), (0.0, 100.0, 0.0), hours=1000.0)


def _sweep_folder(tmp_path):
    folder = tmp_path / "sweep"
    folder.mkdir()
    (folder / "sweep.json").write_text(json.dumps({"scenario": "isuzu_4jj1_2000rpm.toml"}))
    (folder / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in _rows(0.0)))
    (folder / "baseline.pkl").write_bytes(datapickle.dumps(BASE))
    return folder


def test_the_command_writes_the_time_series_the_summary_the_plot_and_the_animation(tmp_path, capsys):
    out = tmp_path / "life"
    rc = cli.main(["lifetime", SCENARIO, "--sweep", str(_sweep_folder(tmp_path)), "--hours", "0.05",
                   "--rpm", "0", "2", "5", "--out", str(out), "--animate"])
    assert rc == 0, capsys.readouterr().err
    for name in ("lifetime.csv", "summary.csv", "lifetime.png", "lifetime.gif"):
        assert (out / name).stat().st_size > 0
    assert "random rotation" in capsys.readouterr().out


@pytest.mark.parametrize("args, message", [
    (["--rpm", "0", "nan", "1"], "--rpm nan: valid -1000 to 1000 rpm"),
    (["--rpm", "0", "1", "5000"], "--rpm 5000: valid -1000 to 1000 rpm"),
    (["--rpm", "0", "1", "2", "--sweep", "nowhere"], "nowhere holds no sweep (no sweep.json)"),
])
def test_bad_input_to_the_command_is_one_line(tmp_path, capsys, args, message):
    rc = cli.main(["lifetime", SCENARIO, "--hours", "1", "--out", str(tmp_path / "o"), *args])
    err = capsys.readouterr().err
    assert rc == 2 and message in err and len(err.strip().splitlines()) == 1, err
