"""Every unit: built, validated by fmpy, simulated alone, compared with its reference CSV."""
import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from ringfmu.fmi.catalog import UNITS

from .alone import read_reference, simulate

# references are compared across machines: numba compiles for the host CPU (fused
# multiply-adds, its vector math), and the round-off reaches 3e-7 relative near a switch
# (GasNetwork.mdot_upper2 on an AMD EPYC against the machine that wrote the reference);
# a change of physics moves the results by far more
RTOL, ATOL = 1e-6, 1e-7


@pytest.mark.parametrize("name", sorted(UNITS))
def test_fmu_validates(fmu_dir, name):
    assert validate_fmu(str(fmu_dir / f"{name}.fmu")) == []


@pytest.mark.parametrize("name", sorted(UNITS))
def test_fmpy_simulates_every_unit_alone_with_its_defaults(fmu_dir, name):
    """fmpy's own simulate_fmu: the default experiment, every value at its start."""
    result = simulate_fmu(str(fmu_dir / f"{name}.fmu"))
    assert len(result) > 10
    for col in result.dtype.names:
        assert np.all(np.isfinite(result[col])), col


@pytest.mark.parametrize("name", sorted(UNITS))
def test_simulated_alone_matches_reference(fmu_dir, name):
    result = simulate(name, fmu_dir)
    ref = read_reference(name)
    assert set(result.dtype.names) == set(ref)
    masses = [np.abs(v).max() for c, v in ref.items() if c.startswith("m_") and "balance" not in c]
    for col, expected in ref.items():
        scale = max(np.abs(expected).max(), 1e-30)
        if "balance" in col:  # round-off of the masses it balances: compare at their scale
            scale = max(masses)
        np.testing.assert_allclose(result[col], expected, rtol=RTOL, atol=ATOL * scale,
                                   err_msg=f"{name}.{col}")


@pytest.mark.parametrize("name", ["EngineCycle", "RingDynamics"])
def test_the_reference_run_an_fmu_ships_repeats_from_its_own_files(fmu_dir, tmp_path, name):
    """documentation/<Unit>_in.csv and _ref.csv: another tool repeats the run from them
    (here fmpy, reading the inputs as the page says) and gets the result CSV."""
    import zipfile

    from ringfmu.fmi.reference_cases import cases

    with zipfile.ZipFile(fmu_dir / f"{name}.fmu") as z:
        z.extract(f"documentation/{name}_in.csv", tmp_path)
        z.extract(f"documentation/{name}_ref.csv", tmp_path)
    inputs = np.genfromtxt(tmp_path / "documentation" / f"{name}_in.csv", delimiter=",", names=True)
    case = {k: v for k, v in cases()[name].items() if k != "input"}
    result = simulate_fmu(str(fmu_dir / f"{name}.fmu"), input=inputs, **case)
    ref = np.genfromtxt(tmp_path / "documentation" / f"{name}_ref.csv", delimiter=",", names=True)
    for col in ref.dtype.names:
        scale = max(np.abs(ref[col]).max(), 1e-30)
        np.testing.assert_allclose(result[col], ref[col], rtol=RTOL, atol=ATOL * scale, err_msg=col)


def test_crank_reference_is_the_exact_kinematics(fmu_dir):
    """The reference itself is physics: theta grows at omega, x_p follows seed 003."""
    from ringfmu.physics import kinematics as k

    ref = read_reference("CrankKinematics")
    omega = 2000 * np.pi / 30
    theta = np.degrees(omega * ref["time"])
    np.testing.assert_allclose(np.unwrap(ref["theta"], period=720), theta, atol=1e-9)
    g = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
    x, v, a, _ = k.piston_motion(g, np.radians(theta), omega)
    np.testing.assert_allclose(ref["x_p"], x, atol=1e-12)
    np.testing.assert_allclose(ref["a_p"], a, rtol=1e-9)


def test_oil_transport_reference_conserves_the_oil_it_is_given():
    ref = read_reference("OilTransport")
    supplied = 7.2e-3 / 3600 * ref["time"]  # the case's constant supply
    np.testing.assert_allclose(ref["m_supplied"], supplied, rtol=1e-9, atol=1e-18)
    total = ref["m_oil_land2"] + ref["m_loc"] + ref["m_released"]
    np.testing.assert_allclose(total, ref["m_supplied"], rtol=1e-9, atol=1e-18)
    assert np.all(ref["h_max"] >= 0.0) and ref["predictor_active"].max() == 1.0


def test_liner_vaporization_reference_conserves_oil_and_evaporates_in_the_open():
    ref = read_reference("LinerVaporization")
    assert np.abs(ref["m_balance"]).max() < 1e-12 * ref["m_film"].max()
    assert np.all(np.diff(ref["m_vap"]) >= 0.0)
    species = sum(ref[f"mdot_vap{k}"] for k in range(1, 7))
    np.testing.assert_allclose(species, ref["mdot_vap"], rtol=1e-9, atol=1e-20)
    # the lightest species is depleted first: at the oil ring TDC its share falls below fresh oil's
    fresh_mass_share = 0.02 * 310.6 / np.dot([0.02, 0.08, 0.25, 0.30, 0.25, 0.10],
                                             [310.6, 338.65, 366.71, 394.76, 450.87, 506.97])
    y = ref["y_ocr1"][1:]
    assert y.max() <= fresh_mass_share * (1 + 1e-4) and y.min() < fresh_mass_share * (1 - 2e-3)


def test_crankshaft_reference_balances_the_kinetic_energy():
    """Gas work - friction work - dynamometer work = change of kinetic energy (exact for
    the scheme), and the speed stays within 5 % of the held 2000 rpm (one cylinder firing)."""
    ref = read_reference("Crankshaft")
    work = ref["W_gas"] - ref["W_fric"] - ref["W_load"]
    np.testing.assert_allclose(ref["E_kin"] - ref["E_kin"][0], work, rtol=0, atol=1e-9 * ref["E_kin"][0])
    assert np.abs(ref["omega"] / (2000 * np.pi / 30) - 1).max() < 0.05
    assert ref["W_fric"][-1] == pytest.approx(80.0 * 0.06, rel=0.02)  # 80 W for one cycle


def test_lubrication_base_track_and_streak_alone_add_up_to_both(fmu_dir):
    """The liner tracks share nothing: every output of RingLinerLubrication simulated on
    the base track only plus the streak only is the output of both tracks together."""
    from .alone import CASES

    case = CASES["RingLinerLubrication"]
    path = str(fmu_dir / "RingLinerLubrication.fmu")
    run = lambda tracks: simulate_fmu(path, **{**case, "start_values": {
        **case["start_values"], "tracks": tracks}})
    both, base, streak = run("both"), run("base"), run("streak")
    assert np.abs(streak["h_min_streak1"]).max() > 0.0 and np.abs(base["h_min1"]).max() > 0.0
    for col in both.dtype.names[1:]:
        scale = max(np.abs(both[col]).max(), 1e-30)
        np.testing.assert_allclose(base[col] + streak[col], both[col], rtol=1e-12,
                                   atol=1e-12 * scale, err_msg=col)
