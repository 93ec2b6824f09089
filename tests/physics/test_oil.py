"""Lubricant properties (seed 003 Eq. 4-7)."""
import math

import numpy as np
import pytest

from ringfmu.physics import oil


def test_default_oil_reproduces_its_data_points():
    o = oil.sae_10w40()
    assert oil.viscosity(o, 313.15) / oil.density(o, 313.15) == pytest.approx(91.057e-6, rel=1e-12)
    assert oil.viscosity(o, 373.15) / oil.density(o, 373.15) == pytest.approx(14.0e-6, rel=1e-9)


def test_viscosity_falls_with_temperature_and_rises_with_pressure():
    o = oil.sae_10w40()
    T = np.linspace(300.0, 500.0, 41)
    assert np.all(np.diff(oil.viscosity(o, T)) < 0)
    p = np.linspace(1e5, 5e8, 41)
    assert np.all(np.diff(oil.viscosity(o, 400.0, p)) > 0)


def test_low_pressure_limit_is_barus_with_alpha0():
    o = oil.sae_10w40()
    dp = 1e5
    slope = math.log(oil.viscosity(o, o.T0, o.p0 + dp) / oil.viscosity(o, o.T0, o.p0)) / dp
    assert slope == pytest.approx(o.alpha0, rel=1e-3)


def test_density_at_the_reference_state_and_its_compressibility():
    o = oil.sae_10w40()
    assert oil.density(o, o.T0) == pytest.approx(866.0)
    assert oil.density(o, o.T0, o.p0 + 1e9) / 866.0 == pytest.approx(1 + 0.6 / 2.7, rel=1e-12)
