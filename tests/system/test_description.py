"""The ring-pack description: every unit's parameters from one set of facts, read
strictly, refused when it contradicts itself."""
import math
import subprocess
import sys
from pathlib import Path

import pytest

from ringfmu.cli import main
from ringfmu.system import derive, description, scenario, wiring
from ringfmu.system.values import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
DEFAULT = ROOT / "scenarios" / "isuzu_4jj1_2000rpm.toml"


def _variant(tmp_path, old, new, name="variant.toml"):
    text = DEFAULT.read_text()
    assert old in text, old
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_units_that_share_a_parameter_name_get_one_value(fmu_dir, path):
    """The fault that stopped the seed 004 scenarios: one fact, two values on two units."""
    sc = scenario.load(path, fmu_dir)
    seen = {}
    for unit, values in sc.start_values.items():
        for name, value in values.items():
            seen.setdefault(name, {})[unit] = value
    for name, by_unit in seen.items():
        assert len(set(by_unit.values())) == 1, (name, by_unit)


def test_derived_positions_and_clearances_follow_the_drawing(fmu_dir):
    """z from the top ring's upper flank: ring 2's centre lies below ring 1's by half of
    ring 1, the second land, groove 2 less half of ring 2; clearances are groove - ring."""
    sc = scenario.load(DEFAULT, fmu_dir)
    rll, gn, ot, lv = (sc.start_values[u] for u in ("RingLinerLubrication", "GasNetwork",
                                                     "OilTransport", "LinerVaporization"))
    rd = sc.start_values["RingDynamics"]
    assert rll["z_ring1"] == pytest.approx(0.5 * gn["height1"])
    assert rll["z_ring2"] - rll["z_ring1"] == pytest.approx(
        0.5 * gn["height1"] + gn["h_land2"] + rd["groove_width2"] - 0.5 * gn["height2"])
    assert rll["z_ring3"] - rll["z_ring2"] == pytest.approx(
        0.5 * gn["height2"] + gn["h_land3"] + rd["groove_width3"] - 0.5 * gn["height3"])
    assert lv["z_ocr"] == rll["z_ring3"]
    for i in (1, 2, 3):
        assert gn[f"clearance{i}"] == pytest.approx(rd[f"groove_width{i}"] - rd[f"height{i}"])
    assert ot["clearance2"] == gn["clearance2"] and ot["h_land2"] == gn["h_land2"]
    # the oil ring's lands flush with its flanks unless the drawing says otherwise
    assert rll["ocr_land_pitch"] == rd["land_pitch3"] == pytest.approx(
        rd["height3"] - rll["ocr_land_width"])


def test_the_grooves_sit_above_the_pin_by_the_compression_height(fmu_dir, tmp_path):
    """PistonSecondaryMotion's ring heights above the pin: the compression height less the
    crown land, the groove's clearance above the seated ring and half the ring; each lower
    ring by the liner's spacing of the ring centres.  Without a compression height the unit
    cannot place them: one line."""
    sc = scenario.load(ROOT / "scenarios" / "engine_system_isuzu.toml", fmu_dir)
    psm, rll, rd = (sc.start_values[u] for u in ("PistonSecondaryMotion", "RingLinerLubrication",
                                                   "RingDynamics"))
    assert psm["y_ring1"] == pytest.approx(52e-3 - 12e-3 - (rd["groove_width1"] - rd["height1"])
                                           - 0.5 * rd["height1"])
    for i in (2, 3):
        assert psm[f"y_ring{i - 1}"] - psm[f"y_ring{i}"] == pytest.approx(rll[f"z_ring{i}"] - rll[f"z_ring{i - 1}"])
    assert psm["pin_offset"] == sc.start_values["CrankKinematics"]["pin_offset"]
    assert psm["skirt_arc"] == pytest.approx(math.radians(40.0))
    path = _variant(tmp_path, 'compression_height = "52 mm"\n', '')
    engine = tmp_path / "engine.toml"
    engine.write_text((ROOT / "scenarios" / "engine_system_isuzu.toml").read_text()
                      .replace('ring_pack = "isuzu_4jj1_2000rpm.toml"', f'ring_pack = "{path.name}"'))
    with pytest.raises(ScenarioError, match=r"\[piston\] compression_height is missing") as err:
        scenario.load(engine, fmu_dir)
    assert "\n" not in str(err.value)


def test_the_land_oil_runs_for_the_arrangement_the_rings_are_in(fmu_dir, tmp_path):
    """OilTransport's gap and supply positions are the rings' gap positions (issue 20
    item 8: they were the unit's defaults whatever the scenario said)."""
    path = _variant(tmp_path, 'ring3 = "240 deg"', 'ring3 = "17 deg"')
    sc = scenario.load(path, fmu_dir)
    rd, ot = sc.start_values["RingDynamics"], sc.start_values["OilTransport"]
    assert (ot["phi_gap1"], ot["phi_gap2"], ot["phi_supply"]) == (
        rd["phi_gap1"], rd["phi_gap2"], rd["phi_gap3"])
    assert ot["phi_supply"] == pytest.approx(17.0)


def test_the_land_oil_is_at_the_lands_temperature(fmu_dir):
    """The seed 004 engine's second land is stated at 440 K: OilTransport's oil took the
    input's 460 K default before, whatever the description said."""
    sc = scenario.load(ROOT / "scenarios" / "seed004_gasoline_2000rpm_low.toml", fmu_dir)
    assert sc.start_values["OilTransport"]["T_oil"] == pytest.approx(440.0)
    assert sc.start_values["GasNetwork"]["T_land2"] == pytest.approx(440.0)


def test_every_unit_that_takes_the_engine_speed_gets_the_scenarios(fmu_dir):
    """The gas engine runs at 1600 rpm: LinerVaporization's per-cycle mean and the gas
    network's check took the units' 2000 rpm default before."""
    gas = ROOT / "scenarios" / "seed000_gas_engine_1600rpm.toml"
    sc = scenario.load(gas, fmu_dir)
    for unit in ("CrankKinematics", "GasNetwork", "LinerVaporization"):
        assert sc.start_values[unit]["omega"] == pytest.approx(1600 * math.pi / 30), unit


def test_hot_end_gap_is_the_cold_gap_plus_the_bore_growing_more_than_the_ring(fmu_dir):
    """Limit case: ring and liner at 20 degC keep the cold gap; a hotter liner opens it."""
    d = description.from_toml(scenario.read_toml(DEFAULT), "default")
    cold = description.Description({**d.values, "liner": dict(d["liner"], T_top=293.15, T_bottom=293.15),
                                    **{f"land{i}": dict(d[f"land{i}"], temperature=293.15) for i in (1, 2, 3)}})
    assert description.hot_end_gap(cold, 1) == pytest.approx(d["ring1"]["end_gap"], abs=1e-15)
    hot_liner = description.Description({**cold.values, "liner": dict(d["liner"], T_top=393.15, T_bottom=393.15)})
    # ring at the mean of land (20 degC) and liner (120 degC): pi B (a_b 100 - a_r 50)
    grow = math.pi * d["engine"]["bore"] * (11.0e-6 * 100.0 - 11.5e-6 * 50.0)
    assert description.hot_end_gap(hot_liner, 1) - d["ring1"]["end_gap"] == pytest.approx(grow, rel=1e-9)


def test_flank_oil_is_thinner_than_at_40_degC():
    d = description.from_toml(scenario.read_toml(DEFAULT), "default")
    mu40 = d["oil"]["nu40"] * d["oil"]["rho40"]
    assert 0.0 < derive.flank_viscosity(d) < mu40


@pytest.mark.parametrize("old, new, message", [
    ('[groove1]\nwidth = "2.61 mm"', '[groove1]\nwidth = "2.4 mm"',
     r"\[ring1\] height = 2.5 mm does not fit \[groove1\] width = 2.4 mm"),
    ('[groove2]\nwidth = "2.07 mm"\ndepth = "4.0 mm"', '[groove2]\nwidth = "2.07 mm"\ndepth = "2.9 mm"',
     r"\[ring2\] width = 3.4 mm bottoms in its groove: \[groove2\] depth = 2.9 mm"),
    ('compression_height = "52 mm"', 'compression_height = "30 mm"',
     r"ring belt .* = 30.73 mm does not fit \[piston\] compression_height = 30 mm"),
    ('end_gap = "0.40 mm"', 'end_gap = "0.05 mm"', r"\[ring1\] end_gap = 0.05 mm closes hot"),
    ('tangential_force = "15 N"', 'tangential_force = "15 N"\nfree_gap = "10 mm"',
     r"\[ring1\] needs exactly one of tangential_force and free_gap"),
    ('nu100 = "14.0 mm2/s"', 'nu100 = "95 mm2/s"', r"nu100 = 9.5e-05 m2/s must be below nu40"),
    ('land_width = "0.3 mm"', 'land_width = "0.3 mm"\nland_pitch = "2.9 mm"',
     r"\[ring3\] land_pitch = 2.9 mm must exceed land_width = 0.3 mm and keep both lands on the "
     r"ring: at most height - land_width = 2.7 mm"),
])
def test_a_description_that_contradicts_itself_is_refused_naming_both_values(
        fmu_dir, tmp_path, old, new, message):
    with pytest.raises(ScenarioError, match=message):
        scenario.load(_variant(tmp_path, old, new), fmu_dir)


@pytest.mark.parametrize("old, new, message", [
    ('speed = "2000 rpm"', "speed = 1800", r"\[engine\] speed = 1800 has no unit"),
    ('bore = "95.4 mm"', 'bore = "95.4mm"', r"\[engine\] bore = '95.4mm' is not \"number unit\""),
    ('bore = "95.4 mm"', 'bore = "95.4 furlong"', r"unit 'furlong' is not one of m, mm, um"),
    ("cycles = 2", 'cycles = "two"', r"\[run\] cycles = 'two' is not a whole number"),
    ("cycles = 2", "cycles = 0", r"\[run\] cycles = 0 is not a whole number in \[1, "),
    ("cycles = 2", "cycles = 2\ncylces = 3", r"\[run\]: unknown key 'cylces'; valid: cycles"),
    ('bore = "95.4 mm"', 'bore = "95.4 mm"\nbroe = "1 mm"', r"\[engine\]: unknown key 'broe'"),
    ("[drain]", "[drian]\narea = \"1 mm2\"\n\n[drain]", r"top level: unknown key 'drian'"),
    ('T_wall = "450 K"', 'T_wal = "450 K"', r"\[units.EngineCycle\]: unknown key 'T_wal'"),
    ('T_wall = "450 K"', 'T_wall = 450.0', r"\[units.EngineCycle\] T_wall = 450.0 has no unit"),
    ('T_wall = "450 K"', 'T_wall = "450 K"\n\n[units.GasNetwork]\nh_land2 = "4 mm"',
     r"\[units.GasNetwork\] h_land2 is derived from the ring-pack description"),
    ('[ring1]\nheight = "2.5 mm"\n', '[ring1]\n', r"\[ring1\] height is missing"),
    ('name = "', 'name = = "', r"variant.toml: TOML syntax error"),
])
def test_scenario_mistakes_are_one_line_naming_the_file_and_key(fmu_dir, tmp_path, old, new, message):
    path = _variant(tmp_path, old, new)
    with pytest.raises(ScenarioError, match=message) as err:
        scenario.load(path, fmu_dir)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("units, unfed, source", [
    (["FirstGroove"], "FirstGroove", "CrownLand"),  # groove 1 takes only what the crown land blows down
    (["ThirdGroove", "CrownLand"], "ThirdGroove", "ThirdLand"),
    (["SecondGroove", "CrownLand"], None, None),  # the second land releases into groove 2
])
def test_a_unit_no_listed_unit_puts_oil_into_is_refused(fmu_dir, tmp_path, units, unfed, source):
    """A groove listed without the land that feeds it would hold no oil, run after run."""
    path = tmp_path / "variant.toml"
    listed = [u for u in wiring.DEFAULT_SYSTEM if u != "CrownLand"] + units
    path.write_text(DEFAULT.read_text() + f"\n[system]\nunits = {listed!r}\n".replace("'", '"'))
    if unfed is None:
        assert set(units) <= set(scenario.load(path, fmu_dir).units)
        return
    with pytest.raises(ScenarioError, match=rf"lists {unfed} but none of the units that put oil "
                                            rf"into it \({source}\)") as err:
        scenario.load(path, fmu_dir)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_the_command_line_prints_one_line_and_no_traceback(fmu_dir, tmp_path, capsys):
    path = _variant(tmp_path, 'speed = "2000 rpm"', "speed = 1800")
    assert main(["--dest", str(fmu_dir), "simulate", str(path), "--cycles", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "speed = 1800 has no unit" in err[0]
    assert main(["simulate", str(tmp_path), "--dest", str(fmu_dir)]) == 2  # a directory
    assert "is a directory" in capsys.readouterr().err


def test_an_engine_system_takes_its_ring_pack_from_another_scenario(fmu_dir, tmp_path):
    engine = scenario.load(ROOT / "scenarios" / "engine_system_isuzu.toml", fmu_dir)
    pack = scenario.load(DEFAULT, fmu_dir)
    for unit in ("GasNetwork", "RingDynamics", "RingLinerLubrication"):
        assert engine.start_values[unit] == pack.start_values[unit]
    both = tmp_path / "both.toml"
    both.write_text('ring_pack = "x.toml"\n[drain]\narea = "1 mm2"\n')
    with pytest.raises(ScenarioError, match=r"restates \[drain\]"):
        scenario.load(both, fmu_dir)


def test_the_master_imports_neither_the_fmi_layer_nor_the_physics():
    code = ("import sys, ringfmu.master.cosim, ringfmu.master.ssp, ringfmu.master.results, "
            "ringfmu.master.scenario, ringfmu.master.unpacked, ringfmu.master.ordering\n"
            "print(sorted(m for m in sys.modules if m.startswith(('ringfmu.fmi', 'ringfmu.physics', "
            "'ringfmu.system', 'pythonfmu', 'numba', 'torch'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_wiring_names_only_ports_the_units_declare(fmu_dir):
    from ringfmu.master import ssp

    ports = {u: ssp.interface(fmu_dir / f"{u}.fmu")[0] for u in
             {c[0] for c in wiring.CONNECTIONS} | {c[2] for c in wiring.CONNECTIONS}}
    for src, out, dst, inp in wiring.CONNECTIONS:
        assert ports[src][out].causality == "output" and ports[dst][inp].causality == "input"


def test_build_takes_dest_after_the_subcommand(tmp_path, capsys):
    assert main(["build", "--dest", str(tmp_path / "fmus")]) == 0
    assert (tmp_path / "fmus" / "RingPack.ssp").is_file() and (tmp_path / "fmus" / "GasNetwork.fmu").is_file()


@pytest.mark.parametrize("argv, message", [
    (["sweep", str(DEFAULT), "--workers", "0"], "--workers 0: at least 1 worker process"),
    (["sweep", str(DEFAULT), "--max-cycles", "0"], "--max-cycles 0: at least 3 cycles"),
    (["sweep", str(DEFAULT), "--tol", "2"], "--tol 2: valid range (0, 1)"),
    (["sweep", str(DEFAULT), "--transport-cells", "5"], "--transport-cells 5: valid 0"),
    (["sweep", str(DEFAULT), "--transport-cycles", "2"], "--transport-cycles 2: at least 3 cycles"),
    (["sweep", str(DEFAULT), "--scheduler", "tcp://127.0.0.1:9"], "--scheduler tcp://127.0.0.1:9: no Dask scheduler answers"),
    # a count of 0 or below must not fall back to the default, nor run part of the work
    (["simulate", str(DEFAULT), "--cycles", "0"], "--cycles 0: valid >= 1 engine cycle"),
    (["simulate", str(DEFAULT), "--cycles", "-1"], "--cycles -1: valid >= 1 engine cycle"),
    (["sweep", str(DEFAULT), "--step", "0"], "--step 0: valid > 0 deg"),
    (["sweep", str(DEFAULT), "--limit", "-1"], "--limit -1: valid >= 1 arrangement"),
    (["sweep", str(DEFAULT), "--limit", "0"], "--limit 0: valid >= 1 arrangement"),
    (["sweep", str(DEFAULT), "--retries", "-1"], "--retries -1: valid >= 0"),
    (["sweep", str(DEFAULT), "--threshold", "-1"], "--threshold -1: valid >= 0 g/h"),
    (["sweep", str(DEFAULT), "--grid", "7"], "--grid 7: a 7 deg grid does not divide 360 deg"),
    (["train-flowfield", "--epochs", "0"], "--epochs 0: valid >= 1"),
    (["train-flowfield", "--n-train", "0"], "--n-train 0: valid >= 1"),
    (["validate", str(DEFAULT)], "isuzu_4jj1_2000rpm.toml: not an FMU"),
    (["simulate", str(DEFAULT), "--out", str(DEFAULT)], "--out " + str(DEFAULT) + " is a file"),
    (["simulate", str(DEFAULT), "--save", "/nonexistent/folder/run.state"], "--save /nonexistent/folder/run.state: the folder /nonexistent/folder does not exist"),
])
def test_command_line_mistakes_are_one_line_before_anything_runs(fmu_dir, capsys, argv, message):
    assert main(argv + ["--dest", str(fmu_dir)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
