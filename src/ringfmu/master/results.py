"""Results of a run: a CSV with units in the header, and plots against crank angle."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..fmi.si_units import UNITS


def write_csv(result, path) -> Path:
    """One row per communication point; header cells are "name [unit]" (SI)."""
    path = Path(path)
    cols = result["columns"]
    names = list(cols)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow([f"{n} [{result['units'][n]}]" for n in names])
        w.writerows(np.column_stack([cols[n] for n in names]).tolist())
    return path


def read_csv(path):
    """Inverse of :func:`write_csv`: (columns, units)."""
    with Path(path).open() as f:
        header = next(csv.reader(f))
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    names = [h.rsplit(" [", 1)[0] for h in header]
    units = {n: h.rsplit(" [", 1)[1].rstrip("]") for n, h in zip(names, header)}
    return {n: data[:, i] for i, n in enumerate(names)}, units


def _display(values, unit, display):
    factor, offset = UNITS[unit].display[display]
    return values * factor + offset


def plot_cycle(result, path, title="") -> Path:
    """Cylinder pressure, gas temperature and piston motion over the last cycle."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = result["columns"]
    theta = np.unwrap(cols["CrankKinematics.theta"], period=720.0)
    n = int(round(720.0 / np.median(np.diff(theta))))
    last = slice(max(len(theta) - n - 1, 0), len(theta))
    th = theta[last] - 720.0 * np.round(theta[last][0] / 720.0)
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    if "EngineCycle.p_cyl" in cols:
        axes[0].plot(th, _display(cols["EngineCycle.p_cyl"][last], "Pa", "bar"))
        axes[0].set_ylabel("cylinder pressure [bar]")
        axes[1].plot(th, cols["EngineCycle.T_gas"][last])
        axes[1].set_ylabel("gas temperature [K]")
    ax = axes[2]
    ax.plot(th, _display(cols["CrankKinematics.x_p"][last], "m", "mm"), label="x_p [mm]")
    ax.plot(th, cols["CrankKinematics.v_p"][last], label="v_p [m/s]")
    ax.set_ylabel("piston motion")
    ax.legend(loc="upper right")
    ax.set_xlabel("crank angle [deg] (360 = firing TDC)")
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
