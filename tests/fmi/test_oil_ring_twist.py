"""The oil control ring's two lands on one body (physics.twin_land) through the FMUs:
RingLinerLubrication gives the neutral twist and the films' twist stiffness, which
RingDynamics solves the twist with; both lands carry the ring's load."""
import math

import numpy as np

from ringfmu.physics import kinematics as k

from .host import Host

GEOM = k.CrankGeometry(0.0954, 0.1049, 0.173, 0.0006, 17.5)
OMEGA = 2000 * math.pi / 30
H = math.radians(1.0) / OMEGA
ARCMIN = math.radians(1.0 / 60.0)
LOAD3 = 900.0


def _base_run(fmu_dir, tmp_path, twist3=0.0, steps=360):
    host = Host(fmu_dir / "RingLinerLubrication.fmu", tmp_path).initialize(
        tracks="base", n_liner_nodes=300, h_liner_initial=3e-6)
    out = []
    for n in range(steps):
        x, v = (float(q) for q in k.piston_motion(GEOM, OMEGA * (n + 1) * H, OMEGA)[:2])
        host.set(x_p=x, v_p=v, F_radial3=LOAD3, twist3=twist3)
        host.fmu.doStep(n * H, H)
        out.append(host.get("W_h3", "W_a3", "h_min3", "twist_neutral3", "twist_stiffness_above3",
                            "twist_stiffness_below3", "F_fric3"))
    assert not host.errors()
    host.close()
    return np.array(out)


def test_the_two_lands_carry_the_whole_ring_and_level_lands_ride_level(fmu_dir, tmp_path):
    level = _base_run(fmu_dir, tmp_path)
    sliding = level[20:160]  # mid-stroke, away from the dead centres
    # the radial balance of the whole ring: both lands together carry its load
    np.testing.assert_allclose(sliding[:, 0] + sliding[:, 1], LOAD3, rtol=1e-5)
    # two equal lands at half the load each ride level, and resist a twist either way
    assert np.all(np.abs(sliding[:, 3]) < 1e-3 * ARCMIN)
    assert np.all(sliding[:, 4] > 0.0) and np.all(sliding[:, 5] > 0.0)
    # twisted, the lands' barrels turn: a minimum R twist off the land's centre changes the
    # film, the neutral twist stays that of level lands
    twisted = _base_run(fmu_dir, tmp_path, twist3=10.0 * ARCMIN)[20:160]
    assert not np.allclose(twisted[:, 2], sliding[:, 2], rtol=1e-6)
    assert np.all(np.abs(twisted[:, 3]) < 1e-3 * ARCMIN)


def test_a_stiff_film_holds_the_oil_ring_at_its_neutral_twist(fmu_dir, tmp_path):
    """RingDynamics: a film stiffness far above the ring's own (K ~ 1e3 N m/m per rad)
    holds the oil ring's twist at the neutral twist it is given, on either side; none
    leaves the twist to the ring's own moments."""
    def twist3(**values):
        host = Host(fmu_dir / "RingDynamics.fmu", tmp_path).initialize()
        host.set(load_shift3=1e-4, **values)  # the face load's lever
        host.fmu.doStep(0.0, H)
        out = host.get("twist3")
        host.close()
        return out

    free = twist3()
    assert free > 0.0  # the face load below the centroid twists it
    for neutral in (2.0 * ARCMIN, -0.5 * ARCMIN):
        held = twist3(twist_neutral3=neutral, twist_stiffness_above3=1e8, twist_stiffness_below3=1e8)
        assert abs(held - neutral) < 1e-3 * abs(neutral)
