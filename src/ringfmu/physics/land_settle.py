"""The periodic steady state of the land's oil under a repeating engine cycle (issue 21).

Replaying the cycle until the land stops filling takes thousands of cycles: the oil's
residence time on the land is that long (seed 000 §4.3), while the film near the gap
jets follows each cycle.  The fixed point of the exact cycle map Phi (one cycle of
:func:`.land_oil.step` over the recorded drives) is found in two stages instead:

1. The steady state of a *cycle-averaged* model of the land (:class:`CycleAverage`): the
   change over one cycle of a film frozen through the cycle, every face flux of
   :mod:`.land_oil` (seed 000 Eq. 15 gas shear, Eq. 11 inertia) summed over the cycle's
   drives with the donor chosen by each drive's flow direction.  Away from the gaps the
   film barely moves within a cycle, so the model holds the slow modes of the true map.
   It is solved by pseudo-transient continuation (Kelley & Keyes, SIAM J. Numer. Anal.
   35 (1998) 508: ``(J - I / tau) delta = -change``) with its sparse Jacobian, tau
   growing with each step that does not double the residual; no exact cycle is run.
2. Exact cycles, each pair followed by a Newton step on the exact map with the averaged
   Jacobian, ``h <- Phi(h) + delta, (J(Phi(h)) - I / tau) delta = -(Phi(h) - h)``, until
   the state repeats.  Cells by the gap jets, which a frozen film cannot represent,
   relax within each cycle of Phi.  A step that makes the next cycles' change worse is
   taken back, and plain cycles (the stepped run itself) follow before a shorter one.

The answer is a fixed point of the exact map, which conserves mass to round-off: the
periodic state's rates (LOC, release) balance the supply as in a stepped run.  The oil
the solve puts onto the land is booked in ``FilmState.settled``, so the running balance
stays zero.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import land_kernel, land_oil

TAU0 = 10.0  # first pseudo-time step of the averaged model [cycles]
TAU_MAX = 1e12
#: the averaged model's steady state: its change over a cycle below this share of the
#: cycle's supply (summed |change|); the exact cycles then judge the state
MODEL_TOL = 1e-4
#: a guess that is no film at all has no slope (Eq. 15 goes as h^2): the averaged model
#: starts from this film everywhere [m]
START_FILM = 1e-7
#: a polishing step is taken back when the next cycles change the film GROWTH times as
#: much as after the best step so far; tau then shrinks by SHRINK, else grows by GROW
GROWTH, SHRINK, GROW = 1.5, 0.25, 2.0
#: pseudo-time steps of the averaged model at most (it only starts the exact cycles);
#: tau grows by PTC_GROW on each step taken
PTC_STEPS, PTC_GROW = 60, 1.5
#: the polishing steps' first pseudo-time step [cycles]: a step of the slow modes (the
#: land's residence time is thousands of cycles), its fast modes left to the cycles
POLISH_TAU = 1e3
#: exact cycles between the polishing steps (the fast modes a step stirs relax in one)
RELAX = 2
#: share of a film beyond its full channel the averaged model spills per cycle: fast
#: against the land's slow filling, smooth for Newton (the kernel spills at once)
SPILL = 10.0
#: a step changes no cell by more than its film plus this share of the channel depth
STEP_SCALE = 0.01
#: oil no balance is kept to [m^3]: a femtolitre, some 1e-15 kg, 5e-8 g/h at 1500 rpm if
#: it came every cycle.  A land supplied less than this (a gap arrangement whose rings
#: let next to nothing by) repeats as soon as its change is below it: its round-off is
#: no measure of how far from periodic it is
NOTHING = 1e-18


def _f(b):
    """Seed 000 Eq. 15 without the viscosity ratio, held at BETA_CAP (as the kernel)."""
    b = np.minimum(b, land_kernel.BETA_CAP)
    return b * b * (3.0 + b) / (1.0 - b) ** 3


class CycleAverage:
    """The change over one cycle of a film frozen through the cycle of ``drives`` (each
    lasting dt, a number or one per drive): the face fluxes of :func:`.land_oil.step`, each drive's gas flow and
    inertia summed by the direction it carries the oil (the donor cell)."""

    def __init__(self, land: land_oil.Land, drives, dt: float):
        self.land = land
        self.H_c, self.H_f = land.rows()
        ny, nx = land.ny, land.nx
        self.Axp, self.Axm = np.zeros((ny, nx)), np.zeros((ny, nx))
        self.Ayp, self.Aym = np.zeros((ny + 1, nx)), np.zeros((ny + 1, nx))
        self.Ip = self.Im = 0.0
        self.B = np.zeros(nx)  # inertia thrown through the lower flank's open share
        self.source = np.zeros((ny, nx))  # supply over the cycle [m]
        area = land.dx * land.dy
        for d, dt in zip(drives, _durations(drives, dt)):
            m = d.mu_ratio * dt
            self.Axp += m * np.maximum(d.gas.qx, 0.0)
            self.Axm += m * np.minimum(d.gas.qx, 0.0)
            self.Ayp += m * np.maximum(d.gas.qy, 0.0)
            self.Aym += m * np.minimum(d.gas.qy, 0.0)
            inertia = -d.a_p / (3.0 * d.nu_oil)
            self.Ip += max(inertia, 0.0) * dt
            self.Im += min(inertia, 0.0) * dt
            flank = np.full(nx, float(d.groove_open))
            cols, _, open_ = d.gap_out.arrays
            flank[cols] = open_ + (1.0 - open_) * d.groove_open
            self.B += flank * max(inertia, 0.0) * dt
            sup_cols, sup_share, _ = d.supply_at.arrays
            np.add.at(self.source[0], sup_cols, d.supply * sup_share * dt / area)
            self.source[0] += d.supply_even * dt / (area * nx)
            for row, gap, q in ((0, d.gap_in, d.gap_supply[0]), (-1, d.gap_out, d.gap_supply[1])):
                cols, share, _ = gap.arrays
                np.add.at(self.source[row], cols, q * share * dt / area)
            self.source[-1] += d.gap_supply[2] * dt / (area * nx)
        # the upper flank passes oil up the upper gap, and over the whole flank where the
        # drives say so (the gas leaving into the upper ring's groove)
        self.top = np.array(self.Aym[0]) if drives[0].upper_flank else np.zeros(nx)
        cols = drives[0].gap_in.arrays[0]
        self.top[cols] = self.Aym[0, cols]

    @property
    def supplied(self) -> float:
        """Oil supplied over one cycle [m^3]."""
        return float(self.source.sum()) * self.land.dx * self.land.dy

    def change(self, h):
        """Change of the frozen film h (ny, nx) over one cycle [m]."""
        dx, dy = self.land.dx, self.land.dy
        H_f = self.H_f[:, None]
        fc = _f(h / self.H_c[:, None])
        Fx = (np.roll(fc, 1, axis=1) * self.Axp + fc * self.Axm) * dy  # face i: cells i-1, i
        Fy = np.empty((h.shape[0] + 1, h.shape[1]))
        Fy[1:-1] = ((_f(h[:-1] / H_f[1:-1]) * self.Ayp[1:-1] + _f(h[1:] / H_f[1:-1]) * self.Aym[1:-1])
                    + h[:-1] ** 3 * self.Ip + h[1:] ** 3 * self.Im) * dx
        Fy[0] = _f(h[0] / H_f[0]) * self.top * dx
        Fy[-1] = (_f(h[-1] / H_f[-1]) * self.Ayp[-1] + self.B * h[-1] ** 3) * dx
        div = (np.roll(Fx, -1, axis=1) - Fx) + (Fy[1:] - Fy[:-1])
        # a full channel spills into the row below, the lowest into the groove (the
        # kernel's flooded land), here at SPILL of the excess per cycle
        spill = SPILL * np.maximum(h - self.H_c[:, None], 0.0)
        change = self.source - div / (dx * dy) - spill
        change[1:] += spill[:-1]
        return change

    def jacobian(self, h):
        """d change / dh (sparse, ny nx square) by finite differences over a 5-colouring of
        the 5-point stencil: six evaluations of :meth:`change`."""
        ny, nx = h.shape
        j, i = np.indices((ny, nx))
        colour = (i + 2 * j) % 5  # no two cells of a colour share a neighbour
        base = self.change(h)
        eps = 1e-4 * h + 1e-10
        rows, cols, vals = [], [], []
        for c in range(5):
            mask = colour == c
            dg = self.change(h + eps * mask) - base
            sj, si = j[mask], i[mask]
            for dj, di in ((0, 0), (0, 1), (0, -1), (1, 0), (-1, 0)):
                jj, ii = sj + dj, (si + di) % nx
                ok = (jj >= 0) & (jj < ny)
                rows.append(jj[ok] * nx + ii[ok])
                cols.append(sj[ok] * nx + si[ok])
                vals.append(dg[jj[ok], ii[ok]] / eps[sj[ok], si[ok]])
        return sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                             shape=(ny * nx, ny * nx))


@dataclass(frozen=True)
class Settled:
    """How the periodic state was reached: exact cycles run, iterations, seconds, the
    last cycle's change of the land's oil over its supply and of the film over the film
    (both relative), and the oil the iterations moved onto the land [m^3]."""

    cycles: int
    iterations: int
    seconds: float
    imbalance: float
    repeat: float
    moved: float
    converged: bool


def _durations(drives, dt):
    return np.broadcast_to(np.asarray(dt, dtype=float), (len(drives),))


def cycle(land, state, drives, dt):
    """One cycle of the exact map: every drive for dt (a number or one per drive)."""
    for d, h in zip(drives, _durations(drives, dt)):
        state = land_oil.step(land, state, d, float(h))
    return state


def _ptc(J_of, residual, h, tau, tol, max_iterations, scale):
    """Pseudo-transient continuation toward residual(h) = 0: a step is taken back, and
    tau shortened by SHRINK, when it more than doubles the summed |residual|; else tau
    grows by PTC_GROW (switched evolution relaxation lets tau grow only as the residual
    falls, and a land filling from empty keeps its residual, the supply, for hundreds of
    steps).  Stops below tol or after max_iterations steps."""
    R = residual(h)
    size = float(np.abs(R).sum())
    for _ in range(max_iterations):
        if size <= tol:
            break
        trial = _step(J_of(h), R, h, tau, scale)
        R_trial = residual(trial)
        size_trial = float(np.abs(R_trial).sum())
        if size_trial > 2.0 * size:
            tau *= SHRINK
            continue
        h, R, size, tau = trial, R_trial, size_trial, min(tau * PTC_GROW, TAU_MAX)
    return h


def _step(J, R, h, tau, scale):
    """h after the pseudo-time step (J - I / tau) delta = -R, each cell's change bounded
    by its film plus ``scale``, and no film below zero.  A linear step from a thin film
    would pile a supply it cannot yet carry away into its cell: Eq. 15's flux goes as
    h^2, so an empty cell has no slope and the solve sends its change toward R tau.  The
    bound is the cell's own, so that such a cell does not shorten the step of every
    other (one of the gas engine's 64 000 cells held the whole land still)."""
    delta = spla.spsolve(J - sp.identity(J.shape[0], format="csc") / tau, -R.ravel())
    limit = h + scale
    return np.maximum(h + np.clip(delta.reshape(h.shape), -limit, limit), 0.0)


def settle(land, state, drives, dt, tol=1e-3, max_iterations=400):
    """The periodic state of the film under the repeating ``drives`` (each lasting dt, a
    number or one per drive), from ``state``: stops when one exact cycle changes the
    land's oil by at most ``tol`` of its supply and the film by at most ``tol`` of itself
    (sum |dh| / sum h), or after ``max_iterations`` polishing steps (the averaged model
    takes at most PTC_STEPS).

    First the cycle-averaged model's own steady state (:func:`_ptc`, no exact cycle),
    then exact cycles, each pair followed by a Newton step on the exact map with the
    averaged Jacobian until the state repeats.  Returns (state after its last exact
    cycle, :class:`Settled`)."""
    t0 = time.perf_counter()
    model = CycleAverage(land, drives, dt)
    supplied = model.supplied
    area = land.dx * land.dy
    scale = STEP_SCALE * model.H_c.min()
    h = _ptc(model.jacobian, model.change, state.h + START_FILM, TAU0,
             MODEL_TOL * supplied / area, PTC_STEPS, scale)
    tau = POLISH_TAU
    moved = float(h.sum() - state.h.sum()) * area
    state = replace(state, h=h, settled=state.settled + moved)
    n_cycles, it, best = 0, 0, None
    for it in range(max_iterations + 1):
        for _ in range(RELAX):
            before, state = state, cycle(land, state, drives, dt)
        n_cycles += RELAX
        R = state.h - before.h
        film, size = float(state.h.sum()), float(np.abs(R).sum())
        imbalance = abs(float(R.sum())) * area / max(supplied, NOTHING)
        repeat = size / max(film, NOTHING / area)
        if imbalance <= tol and repeat <= tol or it == max_iterations:
            break
        if best is not None and size > GROWTH * best[1]:
            # the step made it worse: back, and plain cycles before a shorter step (a
            # step retried from the same state at the shortest tau repeats exactly)
            state, size, R = best
            tau = max(tau * SHRINK, 1.0)
            best = None
            continue
        if best is not None:
            tau = min(tau * GROW, TAU_MAX)
        best = (state, size, R)
        h = _step(model.jacobian(state.h), R, state.h, tau, scale)
        added = float(h.sum() - state.h.sum()) * area
        moved += added
        state = replace(state, h=h, settled=state.settled + added)
    report = Settled(n_cycles, it, time.perf_counter() - t0, imbalance, repeat, moved,
                     imbalance <= tol and repeat <= tol)
    return state, report
