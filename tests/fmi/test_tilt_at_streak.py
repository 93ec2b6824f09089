"""A ring's face turned by its twist (RingDynamics) and, where the streak runs, with the
groove flanks by the piston's tilt, tilt cos(phi_gap3) (issue 23): a barrel of radius R
turned by tau is the same barrel with its minimum R tau nearer its upper edge."""
import math

import numpy as np
import pytest

from ringfmu.physics import kinematics as k

from .host import Host

GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
OMEGA = 2000 * math.pi / 30
H = math.radians(1.0) / OMEGA
R = 0.18  # the default barrel radius of both compression rings
OFFSETS = (0.3e-3, 0.4e-3)  # their default barrel minima below the face centre
TAU = 1.0e-3


def _streak_run(fmu_dir, tmp_path, steps=540, **values):
    """The streak's scraping rates over a cycle's first 540 deg from a 5 um streak."""
    host = Host(fmu_dir / "RingLinerLubrication.fmu", tmp_path).initialize(
        tracks="streak", n_liner_nodes=300, **values)
    out = []
    for n in range(steps):
        x, v = (float(q) for q in k.piston_motion(GEOM, OMEGA * (n + 1) * H, OMEGA)[:2])
        host.set(x_p=x, v_p=v, q_ocr1=150.0, q_ocr2=120.0, F_radial3=900.0)
        host.fmu.doStep(n * H, H)
        out.append(host.get("mdot_up_scrape1", "mdot_down_scrape1", "mdot_down_scrape2",
                            "h_min_streak1", "h_min_streak2"))
    host.close()
    return np.array(out)


def test_a_tilted_groove_moves_the_barrel_minimum_by_R_tau(fmu_dir, tmp_path):
    """tilt at the thrust side (phi_gap3 = 0) is the face with its minimum R tau higher;
    90 deg off, no turn at all; at the anti-thrust side, the opposite turn."""
    tilted = _streak_run(fmu_dir, tmp_path, tilt=TAU, phi_gap3=0.0)
    moved = _streak_run(fmu_dir, tmp_path, face_offset1=OFFSETS[0] - R * TAU,
                        face_offset2=OFFSETS[1] - R * TAU)
    np.testing.assert_allclose(tilted, moved, rtol=1e-12, atol=0.0)
    level = _streak_run(fmu_dir, tmp_path)
    assert not np.allclose(tilted[:, 3], level[:, 3])  # the film under the turned face differs
    np.testing.assert_allclose(_streak_run(fmu_dir, tmp_path, tilt=TAU, phi_gap3=90.0), level,
                               rtol=1e-9, atol=0.0)
    np.testing.assert_allclose(_streak_run(fmu_dir, tmp_path, tilt=-TAU, phi_gap3=180.0), tilted,
                               rtol=1e-9, atol=0.0)


def _both_tracks_run(fmu_dir, tmp_path, steps=360, **values):
    host = Host(fmu_dir / "RingLinerLubrication.fmu", tmp_path).initialize(n_liner_nodes=300, **values)
    out = []
    for n in range(steps):
        x, v = (float(q) for q in k.piston_motion(GEOM, OMEGA * (n + 1) * H, OMEGA)[:2])
        host.set(x_p=x, v_p=v, F_radial1=400.0, F_radial2=300.0, F_radial3=900.0,
                 **{name: val for name, val in values.items() if name.startswith("twist")})
        host.fmu.doStep(n * H, H)
        out.append(host.get("h_min1", "h_min2", "P_fric1", "mdot_down_scrape1", "mdot_to_land3",
                            "h_min_streak1", "load_shift1"))
    host.close()
    return np.array(out)


def test_a_twisted_ring_runs_as_the_barrel_with_its_minimum_moved(fmu_dir, tmp_path):
    """twist{i} turns ring i's face on both tracks (load_shift then from the turned
    minimum, as RingDynamics takes it)."""
    twisted = _both_tracks_run(fmu_dir, tmp_path, twist1=TAU, twist2=-TAU)
    moved = _both_tracks_run(fmu_dir, tmp_path, face_offset1=OFFSETS[0] - R * TAU,
                             face_offset2=OFFSETS[1] + R * TAU)
    np.testing.assert_allclose(twisted, moved, rtol=1e-12, atol=0.0)
    assert not np.allclose(twisted[:, 0], _both_tracks_run(fmu_dir, tmp_path)[:, 0])


def test_a_tilt_that_turns_the_minimum_off_the_face_is_refused(fmu_dir, tmp_path):
    host = Host(fmu_dir / "RingLinerLubrication.fmu", tmp_path).initialize(
        tracks="streak", n_liner_nodes=300, phi_gap3=0.0)
    host.set(tilt=0.01)
    with pytest.raises(Exception):
        host.fmu.doStep(0.0, H)
    assert any("twist1 = 0 rad and tilt = 0.01 rad turn ring 1's barrel minimum off its face" in m
               for m in host.errors()), host.errors()
    host.close()


def _sides_run(fmu_dir, tmp_path, **values):
    """The base track over the first downstroke from TDC: (h_min, F_fric) of rings 1 and 2
    on the base track, at the thrust side and at the anti-thrust side."""
    host = Host(fmu_dir / "RingLinerLubrication.fmu", tmp_path).initialize(
        tracks="base", n_liner_nodes=300, **values)
    out = []
    for n in range(179):
        x, v = (float(q) for q in k.piston_motion(GEOM, OMEGA * (n + 1) * H, OMEGA)[:2])
        host.set(x_p=x, v_p=v, F_radial1=400.0, F_radial2=300.0, F_radial3=900.0)
        host.fmu.doStep(n * H, H)
        out.append(host.get(*(f"{q}{side}{i}" for i in (1, 2) for side in ("", "_thrust", "_anti")
                              for q in ("h_min", "F_fric"))))
    host.close()
    return np.array(out).reshape(-1, 2, 3, 2)  # step, ring, (base, thrust, anti), (h_min, F_fric)


def test_the_thrust_and_anti_thrust_sides_turn_with_the_tilt_and_leave_the_oil_alone(
        fmu_dir, tmp_path):
    """The thrust side's face turns by +tilt, the anti-thrust side's by -tilt (cos 0, cos
    180; the identity with a turned face is physics.liner_oil's test): the sides swap
    exactly with the tilt's sign, they differ, and the base track's oil does not see
    them; untilted, all three agree."""
    tilted, mirrored = _sides_run(fmu_dir, tmp_path, tilt=TAU), _sides_run(fmu_dir, tmp_path, tilt=-TAU)
    np.testing.assert_array_equal(tilted[:, :, 1], mirrored[:, :, 2])
    np.testing.assert_array_equal(tilted[:, :, 2], mirrored[:, :, 1])
    assert not np.allclose(tilted[:, 0, 1, 0], tilted[:, 0, 2, 0])
    level = _sides_run(fmu_dir, tmp_path)
    np.testing.assert_array_equal(level[:, :, 1], level[:, :, 0])
    np.testing.assert_array_equal(level[:, :, 2], level[:, :, 0])
    np.testing.assert_array_equal(tilted[:, :, 0], level[:, :, 0])
