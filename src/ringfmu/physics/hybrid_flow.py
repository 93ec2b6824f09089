"""Hybrid gas flow on a land (seed 000 §3.3): pressure-driven away from the gaps, the
data-driven field of :mod:`~.flow_predictor` in the window around the upper ring gap.

The predictor is used whichever way gas flows through the upper gap (a jet down into
the land, or reverse flow converging into the gap), with the lower ring's gap outside
the window or inside it (its position and share of the gap's flow are inputs, as seed
000 §3.3 takes the relative position of the inlet and outlet gaps), while every
parameter (pressure ratio and land gas temperature included) is inside the design space
it was trained on; otherwise the pressure-driven field holds everywhere.  The window's
side and groove shares are read from the pressure-driven solution at the window's
edges, so the two models meet there.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import land_cfd, oil as oil_props
from .gas import R_AIR
from .land_cfd import HALF_WIDTH, NX, NY, gas_viscosity
from .land_oil import Drive, GasField, Land, far_field


def window_params(land: Land, field: GasField, i_in: int, Q_in: float, gap_width: float,
                  p_in: float, p_out: float, T_gas: float, lower=(0.0, 0.0)):
    """Predictor parameters of the window centred on column i_in, or None without flow
    through the gap.  The shares of the gap's flow through the window's sides (the +x
    side's, and what the sides and the lower ring's gap leave to the groove) come from
    the pressure-driven field: with the land's stream passing the gap, one side carries
    gas the other way.  ``lower``: where the lower ring's gap lies in the window [land
    heights from its centre] and its flow over the upper gap's (0, 0: outside)."""
    if Q_in == 0.0:
        return None
    half = int(round(HALF_WIDTH * land.section.height / land.dx))
    Q_right = field.qx[:, (i_in + half + 1) % land.nx].sum() * land.dy
    Q_left = -field.qx[:, (i_in - half) % land.nx].sum() * land.dy
    s = land.section
    offset, share = lower
    return np.array([s.height, s.clearance, s.chamfer_top, s.chamfer_bottom, gap_width, offset, share,
                     Q_right / Q_in, 1.0 - (Q_right + Q_left) / Q_in - share, T_gas, p_in, p_out])


def hybrid_field(land: Land, weights, predictor, gap_in, gap_out, Q_in, Q_out, Q_top, Q_bottom,
                 gap_width, p_in, p_out, T_gas):
    """Gas face flows of the land and whether the predictor was used.

    Arguments as :func:`~.land_oil.far_field`, plus the upper gap's width [m], the
    pressures above and below the upper ring [Pa] and the land's gas temperature [K];
    predictor may be None.
    """
    field = far_field(land, weights, gap_in, gap_out, Q_in, Q_out, Q_top, Q_bottom)
    if predictor is None:
        return field, False
    i_in = gap_in.centre
    L = land.section.height
    params = window_params(land, field, i_in, Q_in, gap_width, p_in, p_out, T_gas)
    if params is None or p_in == p_out:  # no flow through the gap, or none the window knows
        return field, False
    # the window's inlet on the gap's centre (not the centre of a column, or of a
    # window cell): the near-gap flow decides whether the oil beside the gap enters it
    x_centre = _middle(land, gap_in) - land_cfd.inlet_offset(land_cfd.WindowCase.from_params(params))
    C = land.circumference
    rel_out = (_middle(land, gap_out) - x_centre + 0.5 * C) % C - 0.5 * C
    if abs(rel_out) < HALF_WIDTH * L + land.dx:  # inside the window (or at its edge: untrained)
        params = window_params(land, field, i_in, Q_in, gap_width, p_in, p_out, T_gas,
                               (rel_out / L, Q_out / Q_in))
    if not predictor.in_design_space(params):
        return field, False
    qx_n, qy_n = predictor.predict(params)
    scale = Q_in / L
    (idx, at_x), (cells, at_y) = _window(land, round(x_centre / land.dx, 6))
    far = GasField(field.qx[:, idx].copy(), field.qy[:, cells].copy())
    qx = _bilinear(qx_n * scale, *at_x)  # qx at the x faces (rows' centres)
    qy = far.qy.copy()
    qy[1:-1] = _bilinear(qy_n * scale, *at_y)  # qy at the interior y faces
    field.qx[:, idx], field.qy[:, cells] = _conserve(land, qx, qy, far)
    return field, True


def _conserve(land: Land, qx, qy, far: GasField):
    """The window's field, interpolated onto the land's grid, made to conserve mass there.

    Interpolation from the predictor's coarser cells spreads the gap's sink or jet over
    cells beside the gap, so the flow into and out of the gap's own cells was off by more
    than half the gap's flow.  As the CFD's own projection step (Chorin; Sherman 1978,
    J. Appl. Meteor. 17, 312-319, for a mass-consistent adjustment of an interpolated
    field), the least change that restores every cell's balance is the gradient of a
    potential with the channel depth as weight: q += -H grad(lambda), with
    div(H grad lambda) the cells' imbalance against the pressure-driven field (which
    conserves mass) over the same cells.  The window's outer faces keep that field's
    flows, so the two models meet there exactly and the adjusted field is irrotational
    apart from the predictor's own vortex."""
    qx[:, [0, -1]] = far.qx[:, [0, -1]]
    dx, dy = land.dx, land.dy
    outflow = lambda a, b: (a[:, 1:] - a[:, :-1]) * dy + (b[1:] - b[:-1]) * dx
    imbalance = outflow(far.qx, far.qy) - outflow(qx, qy)
    lam = _projector(land, qx.shape[1] - 1)(imbalance.ravel()).reshape(imbalance.shape)
    H_c, H_f = land.rows()
    qx[:, 1:-1] -= H_c[:, None] * (lam[:, 1:] - lam[:, :-1]) / dx
    qy[1:-1] -= H_f[1:-1, None] * (lam[1:] - lam[:-1]) / dy
    return qx, qy


@lru_cache(maxsize=16)
def _projector(land: Land, m: int):
    """Solver of div(H grad lambda) = r (outflow per cell) on ny x m cells with no flow
    through the outer faces; lambda pinned in one cell (r sums to zero)."""
    ny, dx, dy = land.ny, land.dx, land.dy
    H_c, H_f = land.rows()
    k = np.arange(ny * m).reshape(ny, m)
    a, b, c = [k[:, :-1].ravel(), k[:-1].ravel()], [k[:, 1:].ravel(), k[1:].ravel()], [
        np.repeat(H_c * dy / dx, m - 1), np.repeat(H_f[1:-1] * dx / dy, m)]
    a, b, c = (np.concatenate(v) for v in (a, b, c))
    A = sp.coo_matrix((np.concatenate([c, c, -c, -c]), (np.concatenate([a, b, a, b]),
                                                        np.concatenate([a, b, b, a]))),
                      shape=(ny * m, ny * m)).tolil()
    A[0, :] = 0.0
    A[0, 0] = 1.0
    lu = spla.splu(A.tocsc())

    def solve(r):
        r = r.copy()
        r[0] = 0.0
        return lu.solve(r)
    return solve


class FieldMemo:
    """:func:`hybrid_field` of one land, remembered for its last inputs.

    The gas field is a function of the gas inputs alone (not of the oil), and a periodic
    cycle (the master's replay) brings the same inputs back every cycle, so its fields
    are solved once.  The fields kept take at most ``memory`` bytes; they are read-only
    (shared with the caller).  Not part of a pickled state (a restored one starts empty).
    """

    def __init__(self, land: Land, weights, predictor, memory=64e6):
        self.land, self.weights, self.predictor = land, weights, predictor
        cells = land.ny * land.nx + (land.ny + 1) * land.nx
        self.size = max(8, int(memory // (8 * cells)))
        self._fields = OrderedDict()

    def __call__(self, gap_in, gap_out, Q_in, Q_out, Q_top, Q_bottom, gap_width, p_in, p_out,
                 T_gas):
        key = (gap_in, gap_out, Q_in, Q_out, Q_top, Q_bottom, gap_width, p_in, p_out, T_gas)
        hit = self._fields.get(key)
        if hit is not None:
            self._fields.move_to_end(key)
            return hit
        field, used = hybrid_field(self.land, self.weights, self.predictor, *key)
        field.qx.setflags(write=False)
        field.qy.setflags(write=False)
        self._fields[key] = field, used
        if len(self._fields) > self.size:
            self._fields.popitem(last=False)
        return field, used

    def __getstate__(self):
        return {**self.__dict__, "_fields": OrderedDict()}


def _middle(land: Land, opening) -> float:
    """Centre of an opening [m]: its columns' centres weighted by its width in each."""
    cols, share, _ = opening.arrays
    rel = (cols - opening.centre + land.nx // 2) % land.nx - land.nx // 2
    return (opening.centre + 0.5 + float(share @ rel)) * land.dx


@lru_cache(maxsize=256)
def _window(land: Land, at: float):
    """Where the window centred at ``at`` cells (x / dx) meets the land grid: the
    x-face columns and the cells strictly inside it, each with the bilinear weights from
    the predictor's cell-centre grid (linear extrapolation at its edges), which depend
    on the grid only."""
    L, dx, dy = land.section.height, land.dx, land.dy
    Wh = HALF_WIDTH * L
    xw = -Wh + (np.arange(NX) + 0.5) * 2.0 * Wh / NX
    yw = (np.arange(NY) + 0.5) * L / NY
    x_centre = at * dx
    i_in = int(np.floor(at))
    half = int(Wh / dx) - 2
    cols = np.arange(i_in - half + 1, i_in + half + 1)  # x faces strictly inside
    cells = np.arange(i_in - half + 1, i_in + half)
    X, Y = np.meshgrid(cols * dx - x_centre, (np.arange(land.ny) + 0.5) * dy)
    at_x = _weights(yw, xw, Y, X)
    X, Y = np.meshgrid((cells + 0.5) * dx - x_centre, np.arange(1, land.ny) * dy)
    at_y = _weights(yw, xw, Y, X)
    return (cols % land.nx, at_x), (cells % land.nx, at_y)


def _weights(yw, xw, Y, X):
    """Lower corner indices and fractions of the points (Y, X) on the grid (yw, xw), as
    scipy's RegularGridInterpolator finds them (fractions outside [0, 1] extrapolate)."""
    iy = np.clip(np.searchsorted(yw, Y) - 1, 0, len(yw) - 2)
    ix = np.clip(np.searchsorted(xw, X) - 1, 0, len(xw) - 2)
    return iy, ix, (Y - yw[iy]) / (yw[iy + 1] - yw[iy]), (X - xw[ix]) / (xw[ix + 1] - xw[ix])


def _bilinear(v, iy, ix, ty, tx):
    return ((1.0 - ty) * ((1.0 - tx) * v[iy, ix] + tx * v[iy, ix + 1])
            + ty * ((1.0 - tx) * v[iy + 1, ix] + tx * v[iy + 1, ix + 1]))


@dataclass(frozen=True)
class LandFlows:
    """GasNetwork's flows around a land and its state, for one step.

    mdot_in: through the upper gap into the land (+ down); mdot_out: through the lower
    gap out of it; mdot_top: under the upper ring's lower flank into the land; mdot_bottom:
    over the lower ring's upper flank into its groove [kg/s]; p_in, p_land [Pa]: above
    the upper ring and in the land; T_gas [K].
    """

    mdot_in: float
    mdot_out: float
    mdot_top: float
    mdot_bottom: float
    p_in: float
    p_land: float
    T_gas: float


def drive_for(land: Land, weights, predictor, flows: LandFlows, oil, T_oil, a_p, supply_mass,
              x_supply, x_in, x_out, widths, groove_open, memo: FieldMemo | None = None,
              streak_mass=None, gap_mass=(0.0, 0.0, 0.0), upper_flank=False, flank_mass=0.0):
    """The :class:`~.land_oil.Drive` of one step and whether the predictor was used
    (the gas field from ``memo`` when given, a :class:`FieldMemo` of the same land).

    supply_mass [kg/s] reaches the land; streak_mass [kg/s] of it at x_supply (behind the
    oil control ring gap), the rest evenly around the land (None: all of it at x_supply);
    gap_mass [kg/s] (3,) comes in through the upper and the lower gap from the land
    beyond, and from below over the lower ring's upper flank; flank_mass [kg/s] from
    above over the upper ring's lower flank (out of its groove), evenly along the top
    row as the even supply; upper_flank: the gas
    leaving over the upper ring's lower flank takes the oil with it (land_oil.Drive).
    widths [m]: the running (hot) end gaps of the upper and lower rings and the streak's
    width (the oil control ring's running gap), centred at x_in, x_out and x_supply [m].

    Gas volume flows at the land's density (isothermal ideal gas), mu_gas by
    Sutherland, oil viscosity and density by :mod:`~.oil` at T_oil [K].  The film is
    kept as the volume its mass has at the oil's reference density (rho0), so that the
    oil mass balance holds while T_oil changes; the kinematics use the density at T_oil.
    """
    rho_gas = flows.p_land / (R_AIR * flows.T_gas)
    w_in, w_out, w_streak = widths
    gap_in, gap_out = land.opening(x_in, w_in), land.opening(x_out, w_out)
    field_of = memo or (lambda *args: hybrid_field(land, weights, predictor, *args))
    field, used = field_of(gap_in, gap_out, flows.mdot_in / rho_gas, flows.mdot_out / rho_gas,
                           flows.mdot_top / rho_gas, flows.mdot_bottom / rho_gas, w_in,
                           flows.p_in, flows.p_land, flows.T_gas)
    mu_oil = float(oil_props.viscosity(oil, T_oil))
    rho_oil = float(oil_props.density(oil, T_oil))
    point = supply_mass if streak_mass is None else streak_mass
    drive = Drive(gas=field, mu_ratio=float(gas_viscosity(flows.T_gas)) / mu_oil,
                  nu_oil=mu_oil / rho_oil, a_p=a_p, supply=point / oil.rho0,
                  supply_at=land.opening(x_supply, w_streak), gap_in=gap_in, gap_out=gap_out,
                  groove_open=groove_open,
                  supply_even=(supply_mass - point + flank_mass) / oil.rho0,
                  gap_supply=tuple(m / oil.rho0 for m in gap_mass), upper_flank=upper_flank)
    return drive, used
