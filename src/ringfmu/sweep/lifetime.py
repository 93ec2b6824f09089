"""LOC over an engine's life: the sweep's LOC map followed along the rings' rotation
(issue 23, seed 000 §4.4).

Every LOC mechanism depends on where the three ring gaps sit, and the rings turn, so
seed 000 gives a range.  Here the gaps turn at constant speeds about the bore axis from
their start angles, and the LOC per mechanism at each instant is the sweep's map at the
arrangement of that instant.  The speeds are the user's (``ringfmu lifetime --rpm``, from
a marker or tracer test of their engine): the RingRotation unit that would predict them is
blocked until published rotation measurements are at hand to calibrate it.

The map: the sweep's rows (the top ring gap at one angle, the others anywhere) as a
function of the second and oil ring gap angles from the top ring gap, (d2, d3) on the
torus, linear on the Delaunay triangles of the rows tiled once around each way, so it is
periodic and exact at each row.  What the gaps' absolute angles change (bore distortion
orders, the thrust side) is not in the map, since the sweep holds the top ring gap still.
The liner's vaporization is the baseline's (it depends on the top ring's rotation, seed
000 Fig. 19, which the sweep gives at rest and turning fast only: both are reported).

The instants are close enough that no relative gap angle moves more than ``max_step``
[deg] between two (0.5 deg, the sweep's finest refinement beside the top ring gap).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.interpolate import LinearNDInterpolator

MECHANISMS = ("up_scraping", "reverse_flow")
#: at most this many instants (a finer step would need a coarser ``max_step``)
MAX_INSTANTS = 4_000_000


@dataclass
class LocMap:
    """LOC per mechanism [kg/s] over (d2, d3) [deg], from a sweep's rows."""

    points: dict  # mechanism -> (n, 2) array of (d2, d3)
    values: dict  # mechanism -> (n,) array
    vaporization: tuple  # the liner's, top ring at rest and turning fast [kg/s]

    @classmethod
    def from_rows(cls, rows, base) -> "LocMap":
        """The rows of one sweep (``phi1`` the same in all); an arrangement whose value of a
        mechanism is unknown (NaN: its oil transport failed) is left out of that one."""
        if not rows:
            raise ValueError("the sweep has no finished arrangement")
        phi1 = {r["phi1"] for r in rows}
        if len(phi1) > 1:
            raise ValueError(f"the sweep's top ring gap takes {len(phi1)} angles; the map needs one")
        d = np.array([((r["phi2"] - r["phi1"]) % 360.0, (r["phi3"] - r["phi1"]) % 360.0)
                      for r in rows])
        points, values = {}, {}
        for m in MECHANISMS:
            v = np.array([r[m] for r in rows], dtype=float)
            known = np.isfinite(v)
            if known.sum() < 3:
                raise ValueError(f"the sweep knows {m} at {known.sum()} arrangements; the map "
                                 f"needs 3 at least")
            points[m], values[m] = d[known], v[known]
        vap = base.get("vaporization_range", (base["vaporization"],) * 2)
        return cls(points, values, (float(vap[0]), float(vap[1])))

    @cached_property
    def interpolants(self) -> dict:
        """Mechanism -> the periodic linear interpolant f(d2, d3)."""
        out = {}
        for m in MECHANISMS:
            shifts = np.array([(a, b) for a in (-360.0, 0.0, 360.0) for b in (-360.0, 0.0, 360.0)])
            tiled = (self.points[m][None, :, :] + shifts[:, None, :]).reshape(-1, 2)
            out[m] = LinearNDInterpolator(tiled, np.tile(self.values[m], len(shifts)))
        return out

    def random_average(self, step=0.5) -> dict:
        """Mean over every arrangement alike (rings turning at random, which seed 000 §4.4
        argues against): the map's mean over the torus on a ``step`` grid [kg/s]."""
        g = np.arange(0.0, 360.0, step) + 0.5 * step
        d2, d3 = np.meshgrid(g, g, indexing="ij")
        return {m: float(np.mean(f(d2, d3))) for m, f in self.interpolants.items()}


@dataclass
class Life:
    """Instants [s], gap angles [deg] (3, n), LOC per mechanism [kg/s] at each instant."""

    t: np.ndarray
    phi: np.ndarray
    loc: dict


def instants(rpm, hours: float, max_step: float) -> np.ndarray:
    """Times [s] over ``hours`` such that no relative gap angle moves more than max_step."""
    if not hours > 0.0:
        raise ValueError(f"--hours {hours:g}: valid > 0")
    if not max_step > 0.0:
        raise ValueError(f"--max-step {max_step:g}: valid > 0 deg")
    w = 6.0 * np.asarray(rpm, dtype=float)  # deg/s
    relative = max(abs(w[1] - w[0]), abs(w[2] - w[0]), abs(w[2] - w[1]))  # every pair's
    seconds = hours * 3600.0
    n = 2 if relative == 0.0 else int(math.ceil(seconds * relative / max_step)) + 1
    if n > MAX_INSTANTS:
        raise ValueError(f"--hours {hours:g} at --rpm {' '.join(f'{r:g}' for r in rpm)} needs "
                         f"{n} instants at --max-step {max_step:g} deg; valid: at most "
                         f"{MAX_INSTANTS} (a coarser --max-step or fewer hours)")
    return np.linspace(0.0, seconds, max(n, 2))


def follow(loc_map: LocMap, phi0, rpm, hours: float, max_step=0.5) -> Life:
    """The gaps turning at ``rpm`` (3, about the bore axis, + as phi grows) from ``phi0``
    [deg] over ``hours``, and the map's LOC at each instant."""
    t = instants(rpm, hours, max_step)
    phi = (np.asarray(phi0, dtype=float)[:, None] + 6.0 * np.asarray(rpm, dtype=float)[:, None]
           * t[None, :]) % 360.0
    d2, d3 = (phi[1] - phi[0]) % 360.0, (phi[2] - phi[0]) % 360.0
    return Life(t, phi, {m: f(d2, d3) for m, f in loc_map.interpolants.items()})


def _apart(a, b):
    """Circular distance of two angles [deg]."""
    return np.abs((a - b + 180.0) % 360.0 - 180.0)


def summary(life: Life, loc_map: LocMap, near: float) -> list[dict]:
    """Per mechanism and for the total: the time average, spread and range [kg/s]; the
    share of the time with the oil ring gap within ``near`` deg of the second or the top
    ring gap, where seed 000 §4.4 finds the most LOC, and the random-rotation average."""
    random = loc_map.random_average()
    close = (_apart(life.phi[2], life.phi[1]) < near) | (_apart(life.phi[2], life.phi[0]) < near)
    share = float(close.mean())
    rows = []
    total = sum(life.loc[m] for m in MECHANISMS)
    for name, v, rnd in (*((m, life.loc[m], random[m]) for m in MECHANISMS),
                         ("total (without vaporization)", total, sum(random.values()))):
        rows.append({"mechanism": name, "time average": float(np.mean(v)),
                     "standard deviation": float(np.std(v)), "least": float(np.min(v)),
                     "most": float(np.max(v)), "5 %": float(np.percentile(v, 5)),
                     "95 %": float(np.percentile(v, 95)), "random-rotation average": rnd,
                     f"share of time within {near:g} deg of alignment": share})
    return rows


G_PER_H = 3.6e6


def write(life: Life, path, rows=20000) -> Path:
    """Every k-th instant (at most ``rows``): hours, gap angles [deg], LOC [g/h]."""
    path = Path(path)
    k = max(1, int(math.ceil(len(life.t) / rows)))
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time [h]", "phi1 [deg]", "phi2 [deg]", "phi3 [deg]",
                    *(f"{m} [g/h]" for m in MECHANISMS)])
        for i in range(0, len(life.t), k):
            w.writerow([life.t[i] / 3600.0, *life.phi[:, i], *(life.loc[m][i] * G_PER_H for m in MECHANISMS)])
    return path


def _bins(v, n):
    """v cut into n bins: each bin's least, mean and most (a spike of one instant stays)."""
    k = max(1, len(v) // n)
    b = v[: len(v) // k * k].reshape(-1, k)
    return b.min(axis=1), b.mean(axis=1), b.max(axis=1)


def plot(life: Life, loc_map: LocMap, path, title="", bins=4000) -> Path:
    """Each gap's turns against time, and LOC per mechanism against time (each bin's
    least to most shaded, its mean drawn) with the map's range (the sweep's least to
    most) as a band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hours = _bins(life.t / 3600.0, bins)[1]
    fig, axes = plt.subplots(1 + len(MECHANISMS), 1, figsize=(9, 7), sharex=True)
    for i, label in enumerate(("top ring", "second ring", "oil control ring")):
        turns = np.unwrap(np.radians(life.phi[i])) / (2.0 * np.pi)
        axes[0].plot(hours, _bins(turns, bins)[1], label=label)
    axes[0].set_ylabel("gap position [turns]")
    axes[0].legend(fontsize=8)
    for ax, m in zip(axes[1:], MECHANISMS):
        v = loc_map.values[m] * G_PER_H
        ax.axhspan(v.min(), v.max(), color="0.88", label="the sweep's range")
        lo, mean, hi = _bins(life.loc[m] * G_PER_H, bins)
        ax.fill_between(hours, lo, hi, color="C1", alpha=0.5, lw=0, label="least to most")
        ax.plot(hours, mean, lw=0.8, color="C0", label=m.replace("_", " "))
        ax.set_ylabel("LOC [g/h]")
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("time [h]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def animate(life: Life, path, frames=120, title="") -> Path:
    """GIF: the three gaps turning around the bore, coloured by the LOC of the instant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter

    total = sum(life.loc[m] for m in MECHANISMS) * G_PER_H
    picks = np.linspace(0, len(life.t) - 1, min(frames, len(life.t))).astype(int)
    fig = plt.figure(figsize=(5, 5.4))
    ax = fig.add_subplot(projection="polar")
    ax.set_rlim(0, 3.5)
    ax.set_yticks([1, 2, 3], ["top", "second", "oil"], fontsize=7)
    norm = plt.Normalize(float(total.min()), float(max(total.max(), total.min() + 1e-12)))
    dots = ax.scatter(np.zeros(3), [1, 2, 3], s=120, c=np.zeros(3), cmap="inferno", norm=norm)
    fig.colorbar(dots, ax=ax, shrink=0.6, label="LOC, up-scraping + reverse flow [g/h]")

    def draw(i):
        j = picks[i]
        dots.set_offsets(np.column_stack([np.radians(life.phi[:, j]), [1, 2, 3]]))
        dots.set_array(np.full(3, total[j]))
        ax.set_title(f"{title} {life.t[j] / 3600.0:.2f} h", fontsize=9)
        return (dots,)

    FuncAnimation(fig, draw, frames=len(picks), blit=False).save(path, writer=PillowWriter(fps=12))
    plt.close(fig)
    return Path(path)
