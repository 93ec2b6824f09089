"""`ringfmu train-flowfield`: training data from the land CFD, then the predictor's weights.

Reproducible: the design-space samples, the weight initialisation and the batch order
are drawn from fixed seeds; the data are solved in worker processes (each case is
independent), the training runs with deterministic torch kernels.
"""
from __future__ import annotations

import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from .flowfield_net import FlowFieldNet, ssim
from .physics import land_cfd
from .physics.flow_predictor import DECODER, FC, nearest_base, normalise

from . import MODELS
WEIGHTS = "flowfield.pt"  # the torch state (training, reproducibility)
EXPORTED = "flowfield.npz"  # what the units predict from (numpy, no pickle)
# design space: land height, clearance, chamfers, gap width [m], where the lower ring's
# gap lies in the window [land heights] and the share of the gap's flow it takes, the
# shares of the gap's flow through the window's +x side and into the groove [-], land gas
# temperature [K], p_in, p_out [Pa].
# - Geometry spans the lands of car and truck engines (seed 000 Fig. 11 parametrises the
#   same cross-section; seed 004 Table 1 and the GasNetwork defaults lie inside); the top
#   ring gap from 0.02 mm: the shipped scenarios' running gaps are 0.03-0.45 mm, the gas
#   engine's closing to 0.027 mm hot (a gap narrower than a window cell enters as one
#   cell's jet of its own flow).
# - Pressures from 0.8 bar (the lands of seed 002's naturally aspirated engine fall to
#   0.96 bar); p_in / p_out over a firing cycle: forward up to 100 (seed 000's gas engine
#   reaches 82, 160 bar over a second land near 1 bar, and passes 60 with 30 % of its top
#   ring gap's gas), reverse down to 0.5 (the second land above the crown late in
#   expansion and in exhaust, seed 000 §4.3: 0.88 in its heavy-duty diesel).
# - The shares span side flows of either direction: in forward flow the sides take the
#   jet (+x share 0.45-0.75 over 95 % of the seed 000 diesel's gas), in reverse flow the
#   land's stream toward the second ring gap passes the gap and the groove behind the
#   second ring gives 40-90 % (+x share -0.8 to -0.2).
# - The lower ring's gap inside the window (seed 000 §3.3 takes the relative position of the
#   inlet and outlet gaps as a geometry input; seed 000 §4.4 finds the reverse-flow LOC with
#   the lower two gaps aligned within a few degrees of the top ring gap) for LOWER_SHARE of
#   the cases, up to half a land height from the window's sides, taking up to 1.2 of the
#   gap's flow (the land's stream brings it the rest); else it lies outside (share and
#   offset 0).
LOWER_MAX = 2.5  # [land heights] from the window's centre
LO = np.array([3e-3, 0.15e-3, 0.0, 0.0, 0.02e-3, -LOWER_MAX, 0.0, -1.0, -0.5, 350.0, 0.8e5, 0.8e5])
HI = np.array([8e-3, 0.60e-3, 0.8e-3, 0.8e-3, 0.8e-3, LOWER_MAX, 1.2, 1.5, 1.0, 800.0, 240e5, 30e5])
LOWER_POSITION, LOWER_FLOW = 5, 6  # the lower gap's places in a parameter vector
P_IN, P_OUT = 10, 11  # the pressures' places (last: log-normalised)
MAX_PRESSURE_RATIO, MIN_PRESSURE_RATIO = 100.0, 0.5
NEAR_EQUAL = 1.02  # ratios within this factor of 1 carry too little flow to train on
REVERSE_SHARE = 0.35  # share of the cases with reverse flow
LOWER_SHARE = 0.4  # share of the cases with the lower ring's gap inside the window
REFERENCE = dict(lower_offset=0.0, lower_share=0.0, right_share=0.45, groove_share=0.1, T_gas=450.0,
                 p_in=12e5, p_out=6e5)  # base profiles


def sample(n: int, seed: int) -> np.ndarray:
    """n parameter vectors: uniform geometry and temperature, log-uniform p_out and
    p_in / p_out (forward in [1.02, 100], 35 % reverse in [0.5, 1 / 1.02])."""
    rng = np.random.default_rng(seed)
    u = rng.random((n, len(LO)))
    p = LO + u * (HI - LO)
    p_out = np.exp(np.log(LO[P_OUT]) + u[:, P_OUT] * (np.log(HI[P_OUT]) - np.log(LO[P_OUT])))
    reverse = rng.random(n) < REVERSE_SHARE
    lo = np.where(reverse, np.log(MIN_PRESSURE_RATIO), np.log(NEAR_EQUAL))
    hi = np.where(reverse, -np.log(NEAR_EQUAL), np.log(MAX_PRESSURE_RATIO))
    p[:, P_OUT], p[:, P_IN] = p_out, p_out * np.exp(lo + u[:, P_IN] * (hi - lo))
    outside = rng.random(n) >= LOWER_SHARE
    p[outside, LOWER_POSITION], p[outside, LOWER_FLOW] = 0.0, 0.0
    return p


def case_of(params) -> land_cfd.WindowCase:
    return land_cfd.WindowCase.from_params(params)


def _solve(params):
    flow = land_cfd.solve_window(case_of(params))
    return np.stack([flow.qx, flow.qy]).astype(np.float32), flow.converged


def solve_all(params: np.ndarray, workers: int, label: str):
    """Solve every case; returns fields (n, 2, NY, NX) and the converged flags."""
    with ProcessPoolExecutor(max_workers=workers) as pool:
        out = list(tqdm(pool.map(_solve, params, chunksize=4), total=len(params), desc=label))
    return np.stack([f for f, _ in out]), np.array([c for _, c in out])


def base_geometries(k: int, seed: int) -> np.ndarray:
    """k base geometries at the reference pressures (seed 000: 'a small number')."""
    p = sample(k, seed)
    p[:, LOWER_POSITION:] = [REFERENCE[n] for n in ("lower_offset", "lower_share", "right_share",
                                                    "groove_share", "T_gas", "p_in", "p_out")]
    return p


def train(n_train=2400, n_test=60, n_base=6, epochs=300, seed=2025, workers=2, out=MODELS):
    """Generate the data, train, evaluate on the held-out cases; write weights and card."""
    torch.manual_seed(seed)
    torch.use_deterministic_algorithms(True)
    t0 = time.perf_counter()
    base_p = base_geometries(n_base, seed + 1)
    base_f, _ = solve_all(base_p, workers, "base profiles")
    train_p, test_p = sample(n_train, seed + 2), sample(n_test, seed + 3)
    train_f, train_ok = solve_all(train_p, workers, "training cases")
    test_f, test_ok = solve_all(test_p, workers, "held-out cases")
    t_data = time.perf_counter() - t0

    def tensors(p):
        idx = [nearest_base(q, base_p, LO, HI) for q in p]
        return (torch.as_tensor(base_f[idx]), torch.as_tensor(normalise(p, LO, HI), dtype=torch.float32))

    xb, xp = tensors(train_p)
    y = torch.as_tensor(train_f)
    data_range = float(y.max() - y.min())
    net = FlowFieldNet()
    opt = torch.optim.Adam(net.parameters(), lr=2e-3)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs)
    gen = torch.Generator().manual_seed(seed)
    t1 = time.perf_counter()
    for _ in tqdm(range(epochs), desc="training"):
        for batch in torch.randperm(len(y), generator=gen).split(32):
            pred = net(xb[batch], xp[batch])
            loss = loss_fn(pred, y[batch], data_range)
            opt.zero_grad()
            loss.backward()
            opt.step()
        sched.step()
    t_train = time.perf_counter() - t1
    metrics = held_out_metrics(net, tensors(test_p), test_p, test_f, data_range)
    metrics.update(train=evaluate(net, (xb, xp), y, data_range)["mse"])
    info = dict(n_train=n_train, n_test=n_test, n_base=n_base, epochs=epochs, seed=seed,
                unconverged_train=int((~train_ok).sum()), unconverged_test=int((~test_ok).sum()),
                data_seconds=round(t_data, 1), train_seconds=round(t_train, 1),
                grid=[land_cfd.NY, land_cfd.NX], half_width_land_heights=land_cfd.HALF_WIDTH,
                metrics=metrics)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # tensors and plain numbers only: the file loads with torch's weights-only unpickler
    arrays = {k: torch.as_tensor(np.asarray(v)) for k, v in
              dict(lo=LO, hi=HI, base_params=base_p, base_fields=base_f, test_params=test_p).items()}
    torch.save(dict(state_dict=net.state_dict(), max_ratio=float(MAX_PRESSURE_RATIO),
                    min_ratio=float(MIN_PRESSURE_RATIO), near_equal=float(NEAR_EQUAL), **arrays,
                    metrics=metrics, info=info), out / WEIGHTS)
    export_numpy(out / WEIGHTS, out / EXPORTED)
    (out / "flowfield.json").write_text(json.dumps(info, indent=2) + "\n")
    (out / "flowfield.md").write_text(card(info))
    return info


def loss_fn(pred, target, data_range):
    """Seed 000 Eq. 7: mean squared error plus (1 - SSIM) / 2."""
    mse = ((pred - target) ** 2).flatten(1).mean(1)
    return (mse + 0.5 * (1.0 - ssim(pred, target, data_range))).mean()


def evaluate(net, inputs, target, data_range) -> dict:
    """Normalised MSE (over the target's variance), MSE and SSIM, mean and worst."""
    net.eval()
    with torch.no_grad():
        pred = net(*inputs)
    net.train()
    mse = ((pred - target) ** 2).flatten(1).mean(1)
    nmse = mse / target.flatten(1).var(1)
    s = ssim(pred, target, data_range)
    return dict(mse=float(mse.mean()), nmse_mean=float(nmse.mean()), nmse_max=float(nmse.max()),
                ssim_mean=float(s.mean()), ssim_min=float(s.min()))


def held_out_metrics(net, inputs, params, fields, data_range) -> dict:
    """:func:`evaluate` over the held-out cases, and apart for those with the lower ring's
    gap outside the window and inside it (a jet onto an outlet: the harder fields)."""
    metrics = evaluate(net, inputs, torch.as_tensor(fields), data_range)
    inside = np.asarray(params)[:, LOWER_FLOW] > 0.0
    for name, rows in (("lower_outside", ~inside), ("lower_inside", inside)):
        if rows.any():
            idx = torch.as_tensor(np.flatnonzero(rows))
            metrics[name] = dict(evaluate(net, tuple(t[idx] for t in inputs),
                                          torch.as_tensor(fields[rows]), data_range), n=int(rows.sum()))
    return metrics


def card(info: dict) -> str:
    """The model card of the trained weights (Markdown)."""
    m = info["metrics"]
    names = ("land height", "clearance", "chamfer top", "chamfer bottom", "gap width",
             "lower gap position [land heights]", "lower gap share", "+x side share",
             "groove share", "land gas temperature", "p_in", "p_out")
    rows = "\n".join(f"| {n} | {lo:g} | {hi:g} |" for n, lo, hi in zip(names, LO, HI))
    return f"""# Flow-field predictor (seed 000 Fig. 10)

Weights: `{WEIGHTS}` (torch state dict with design space, base profiles, held-out parameters);
`{EXPORTED}`: the same as plain arrays (FC and decoder layers, the base profiles' latents),
which the units predict from in numpy (no torch at run time, no pickle).
Regenerate: `ringfmu train-flowfield` (seed {info['seed']}).

## Data
- Solver: `ringfmu.physics.land_cfd` (depth-averaged incompressible Navier-Stokes with
  Hele-Shaw wall friction, MAC projection, upwind advection, Prandtl free-jet eddy
  viscosity) on a window of +-{info['half_width_land_heights']:g} land heights around
  the upper ring gap, grid {info['grid'][0]} x {info['grid'][1]} (axial x circumferential);
  jet from the orifice flow of p_in -> p_out through the gap (Cd {land_cfd.CD_GAP}, passage
  depth {land_cfd.GAP_DEPTH * 1e3:g} mm), a choked one as the sonic pseudo-source of
  Birch et al. (1984); reverse flow (p_in < p_out) converging into the gap.
- Cases: {info['n_train']} training, {info['n_test']} held out, {info['n_base']} base
  profiles; not steady after 20000 steps (time-averaged): {info['unconverged_train']}
  training, {info['unconverged_test']} held out.
- Design space (uniform; pressures log-uniform with p_in / p_out in [{NEAR_EQUAL:g}, {MAX_PRESSURE_RATIO:g}]
  forward and, for {REVERSE_SHARE:.0%} of the cases, [{MIN_PRESSURE_RATIO:g}, 1/{NEAR_EQUAL:g}] reverse;
  the lower ring's gap inside the window in {LOWER_SHARE:.0%} of the cases, else outside it,
  position and share 0):

| parameter | low | high |
|---|---|---|
{rows}

## Training
Adam (lr 2e-3, cosine schedule), {info['epochs']} epochs, batch 32, loss MSE + (1 - SSIM)/2
(seed 000 Eq. 7-8). Data generation {info['data_seconds']:g} s, training
{info['train_seconds']:g} s on 2 CPU cores.

## Held-out accuracy (fields normalised by Q_in / L)
- MSE {m['mse']:.4g} (training {m['train']:.4g})
- MSE / variance of the field: mean {m['nmse_mean']:.3g}, worst {m['nmse_max']:.3g}
- SSIM: mean {m['ssim_mean']:.4f}, worst {m['ssim_min']:.4f}
{"".join(_group_line(m, k, label) for k, label in (("lower_outside", "lower ring's gap outside the window"), ("lower_inside", "lower ring's gap inside it")))}"""


def _group_line(m, key, label):
    if key not in m:
        return ""
    g = m[key]
    return (f"- {label} ({g['n']} cases): MSE / variance mean {g['nmse_mean']:.3g}, worst "
            f"{g['nmse_max']:.3g}; SSIM mean {g['ssim_mean']:.4f}, worst {g['ssim_min']:.4f}\n")


def export_numpy(weights, out) -> Path:
    """The trained predictor as plain arrays for numpy inference: the FC and decoder
    layers, the base profiles' latents (the encoder run once here), the design space and
    the held-out parameters; written with np.savez (read back without pickle)."""
    data = torch.load(Path(weights), map_location="cpu", weights_only=True)
    net = FlowFieldNet()
    net.load_state_dict(data["state_dict"])
    net.eval()
    with torch.no_grad():
        latents = net.encoder(torch.as_tensor(np.asarray(data["base_fields"]), dtype=torch.float32))
    state = {k: v.numpy() for k, v in net.state_dict().items()}
    layers = {f"{name}.{part}": state[f"{seq}.{name[-1]}.{part}"]
              for seq, names in (("fc", FC), ("decoder", DECODER)) for name in names
              for part in ("weight", "bias")}
    arrays = {k: np.asarray(data[k]) for k in ("lo", "hi", "base_params", "test_params")}
    scalars = {k: np.float64(data[k]) for k in ("max_ratio", "min_ratio", "near_equal")}
    out = Path(out)
    np.savez(out, latents=latents.numpy(), **layers, **arrays, **scalars)
    return out
