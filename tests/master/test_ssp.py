"""RingPack.ssp: a valid SSP 1.0 system that fmpy reads with every unit and connection."""
import math
import zipfile

import pytest
from fmpy.ssp.ssd import read_ssd
from lxml import etree

from pathlib import Path

from ringfmu.master import scenario as run_scenario, ssp
from ringfmu.system import scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_build_writes_a_valid_ssp_with_every_unit_connection_and_parameter(fmu_dir, tmp_path):
    sc = scenario.load(SCENARIOS / "isuzu_4jj1_2000rpm.toml", fmu_dir)
    fmus = {u: fmu_dir / f"{u}.fmu" for u in sc.units}
    path = ssp.write_ssp(tmp_path / "RingPack.ssp", fmus, sc.connections, [sc])
    assert ssp.validate(path) == []
    system = read_ssd(str(path), validate=True).system
    assert [e.name for e in system.elements] == list(sc.units)
    assert len(system.connections) == len([c for c in sc.connections
                                           if c[0] in sc.units and c[2] in sc.units])
    with zipfile.ZipFile(path) as z:
        ssv = etree.fromstring(z.read("resources/isuzu_4jj1_2000rpm/CrankKinematics.ssv"))
    values = {p.get("name"): float(p[0].get("value")) for p in ssv.iter("{*}Parameter")}
    assert values["bore"] == pytest.approx(0.0954) and values["rod_length"] == pytest.approx(0.173)
    # one name per scenario on every unit's set: a tool that selects sets by name (ecos)
    # gets the whole scenario with it
    with zipfile.ZipFile(path) as z:
        names = {etree.fromstring(z.read(n)).get("name") for n in z.namelist() if n.endswith(".ssv")}
    assert names == {"isuzu_4jj1_2000rpm"}


def test_every_scenario_of_an_ssp_has_its_own_system_description(fmu_dir, tmp_path):
    """SystemStructure.ssd binds the first scenario; <scenario>.ssd each one's sets."""
    scs = [scenario.load(SCENARIOS / f, fmu_dir) for f in ("isuzu_4jj1_2000rpm.toml",
                                                            "seed002_80mm_3400rpm.toml")]
    fmus = {u: fmu_dir / f"{u}.fmu" for u in scs[0].units}
    path = ssp.write_ssp(tmp_path / "RingPack.ssp", fmus, scs[0].connections, scs)
    assert ssp.validate(path) == []
    with zipfile.ZipFile(path) as z:
        assert {"SystemStructure.ssd", "isuzu_4jj1_2000rpm.ssd", "seed002_80mm_3400rpm.ssd"} <= set(z.namelist())
    for sc in scs:
        units, _, starts = ssp.read(path, ssd_name=f"{sc.path.stem}.ssd")
        assert starts["CrankKinematics"]["bore"] == pytest.approx(sc.start_values["CrankKinematics"]["bore"])
    assert ssp.read(path)[2] == ssp.read(path, ssd_name="isuzu_4jj1_2000rpm.ssd")[2]


def test_a_malformed_parameter_set_is_reported(fmu_dir, tmp_path):
    """The check can fail: a ParameterSet without name and parameters breaks the schema."""
    sc = scenario.load(SCENARIOS / "isuzu_4jj1_2000rpm.toml", fmu_dir)
    path = ssp.write_ssp(tmp_path / "bad.ssp", {"CrankKinematics": fmu_dir / "CrankKinematics.fmu"},
                         [], [sc])
    with zipfile.ZipFile(path, "a") as z:
        z.writestr("resources/x.ssv", b"<ssv:ParameterSet xmlns:ssv='http://ssp-standard.org/SSP1/"
                   b"SystemStructureParameterValues' version='1.0'/>")
    assert ssp.validate(path)


def test_the_master_reads_back_what_the_ssp_declares(fmu_dir, tmp_path):
    """Scenario -> .ssp -> scenario: same units, coupling and values (parameters and the
    start values of inputs, e.g. the crank's speed)."""
    for name in ("isuzu_4jj1_2000rpm", "seed002_80mm_3400rpm"):
        sc = scenario.load(SCENARIOS / f"{name}.toml", fmu_dir)
        fmus = {u: fmu_dir / f"{u}.fmu" for u in sc.units}
        path = ssp.write_ssp(tmp_path / f"{name}.ssp", fmus, sc.connections, [sc])
        back = run_scenario.from_ssp(sc, path)
        assert back.units == sc.units
        assert set(back.connections) == {c for c in sc.connections
                                         if c[0] in sc.units and c[2] in sc.units}
        assert back.start_values == sc.start_values
        assert back.start_values["CrankKinematics"]["omega"] == pytest.approx(sc.speed)


def test_omsimulator_reads_the_system_type_and_no_string_connector(fmu_dir, tmp_path):
    """OMSimulator takes the system type from its vendor annotation (a fixed-step master
    at the scenario's step) and refuses String connectors; the String parameters still
    reach every tool through the parameter sets."""
    sc = scenario.load(SCENARIOS / "isuzu_4jj1_2000rpm.toml", fmu_dir)
    fmus = {u: fmu_dir / f"{u}.fmu" for u in sc.units}
    path = ssp.write_ssp(tmp_path / "RingPack.ssp", fmus, sc.connections, [sc])
    assert ssp.validate(path) == []
    with zipfile.ZipFile(path) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": ssp.SSD, "ssc": ssp.SSC, "oms": ssp.OMS}
    master = ssd.find("ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/"
                      "oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", ns)
    assert master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == pytest.approx(math.radians(sc.step_deg) / sc.speed)
    assert ssd.findall(".//ssd:Connector/ssc:String", ns) == []
    strings = {k: v for u in sc.units for k, v in ssp.read(path)[2][u].items() if isinstance(v, str)}
    assert strings and strings == {k: v for u in sc.units for k, v in sc.start_values.get(u, {}).items()
                                   if isinstance(v, str)}
