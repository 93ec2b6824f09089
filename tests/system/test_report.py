"""The run summary's rates: means over the last cycle's steps."""
import numpy as np
import pytest

from ringfmu.master.results import last_cycle
from ringfmu.system import report


def test_a_rates_mean_over_the_last_cycle_is_the_oil_through_it_over_its_time():
    """A slow unit's rate is held over its step (10 deg here, sampled every 0.5 deg) and
    its account grows by it: the summary's mean over the last cycle is the account's growth
    over that cycle's time, not biased by the previous cycle's last step (a spike there)."""
    n, dt = 1440, 0.06 / 1440
    theta = np.arange(2 * n + 1) * 0.5
    step = (np.arange(2 * n + 1) - 1) // 20  # the slow step a sample ends
    rate = (1.0 + np.where(step % 72 == 71, 50.0, 0.0)) * 1e-6  # big in a cycle's last step
    rate[0] = 0.0
    mass = np.cumsum(rate) * dt
    cols = {"CrankKinematics.theta": theta, "Unit.mdot": rate, "Unit.m": mass}
    last, _ = last_cycle(theta)
    through = (mass[-1] - mass[-1 - n]) / (n * dt) * 3.6e6
    assert report._g_per_h(cols, last, "Unit")("mdot") == pytest.approx(through, rel=1e-12)
    assert np.mean(rate[last]) * 3.6e6 != pytest.approx(through, rel=1e-3)  # with the start
