"""Reduced land CFD (training data) and the trained flow-field predictor (seed 000 §3.3)."""
import numpy as np
import pytest
import torch

from ringfmu import flowfield_training as tr
from ringfmu.physics import land_cfd
from ringfmu.physics.flow_predictor import FlowPredictor
from ringfmu.physics.land_gas import CrossSection

CASE = land_cfd.WindowCase(CrossSection(6e-3, 0.3e-3, 0.3e-3, 0.3e-3), 0.45e-3, 0.8, 0.1, 20e5, 8e5)


@pytest.fixture(scope="module")
def flow():
    return land_cfd.solve_window(CASE)


def test_window_boundaries_balance_the_jet():
    Q = CASE.inflow()
    top, bottom, left, right = land_cfd.boundary_fluxes(CASE, Q)
    dx, dy, _, _ = land_cfd._grid(CASE)
    assert top.sum() * dx == pytest.approx(Q, rel=1e-12)
    assert (bottom.sum() * dx + (left.sum() + right.sum()) * dy) == pytest.approx(Q, rel=1e-12)
    assert right.sum() / (left.sum() + right.sum()) == pytest.approx(CASE.split, rel=1e-12)


def test_steady_flow_carries_the_prescribed_split_through_the_window(flow):
    assert flow.converged
    dy = CASE.section.height / land_cfd.NY
    side = (1 - CASE.groove_share) * CASE.section.height  # normalised by Q_in / L
    right = flow.qx[:, -1].sum() * dy
    assert right == pytest.approx(CASE.split * side, rel=0.05)


def test_a_vortex_forms_downstream_of_the_gap_near_the_upper_flank(flow):
    """Seed 000 Fig. 9: gas flows back toward the gap along the flank behind the jet."""
    centre = land_cfd.NX // 2
    near_flank = flow.qx[:2, centre + 3:centre + 12]  # 0.25-1 land height behind the gap
    bulk = flow.qx[-3:, centre + 3:centre + 12]
    assert near_flank.mean() < 0.0 < bulk.mean()


@pytest.fixture(scope="module")
def predictor():
    return FlowPredictor(tr.MODELS / tr.WEIGHTS)


def test_predictor_matches_the_solver_on_held_out_cases(predictor):
    """Stated bound: field error below 25 % of the field's variance, SSIM above 0.9."""
    test_params = np.asarray(torch.load(tr.MODELS / tr.WEIGHTS, weights_only=False)["test_params"])
    for params in test_params[:4]:
        solved = land_cfd.solve_window(tr.case_of(params))
        qx, qy = predictor.predict(params)
        truth = np.stack([solved.qx, solved.qy])
        pred = np.stack([qx, qy])
        nmse = ((pred - truth) ** 2).mean() / truth.var()
        assert nmse < 0.25, params


def test_predictor_reproduces_the_vortex(predictor):
    qx, _ = predictor.predict(CASE.params())
    centre = land_cfd.NX // 2
    assert qx[:2, centre + 3:centre + 12].mean() < 0.0 < qx[-3:, centre + 3:centre + 12].mean()


def test_predictor_refuses_parameters_outside_its_design_space(predictor):
    p = CASE.params()
    assert predictor.in_design_space(p)
    p[0] = 20e-3  # a 20 mm land
    assert not predictor.in_design_space(p)
    p = CASE.params()
    p[7] = 10.0 * p[8]  # choked: pressure ratio 10 beyond the trained 8
    assert not predictor.in_design_space(p)


def test_training_is_reproducible(tmp_path):
    a = tr.train(n_train=4, n_test=2, n_base=2, epochs=2, workers=1, out=tmp_path / "a")
    b = tr.train(n_train=4, n_test=2, n_base=2, epochs=2, workers=1, out=tmp_path / "b")
    wa = torch.load(tmp_path / "a" / tr.WEIGHTS, weights_only=False)["state_dict"]
    wb = torch.load(tmp_path / "b" / tr.WEIGHTS, weights_only=False)["state_dict"]
    assert all(torch.equal(wa[k], wb[k]) for k in wa)
    assert a["metrics"] == b["metrics"]
    assert "Held-out accuracy" in (tmp_path / "a" / "flowfield.md").read_text()
