"""What a run of the ring pack shows its user: the summary lines of the last cycle and
the plots (pressures, piston motion, rings, the second land's film; LOC per cycle)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..master.results import last_cycle
from ..units import UNITS


def _display(values, unit, display):
    factor, offset = UNITS[unit].display[display]
    return values * factor + offset


def _mean(cols, key, last) -> float:
    """The mean of ``key`` over the steps of the last cycle: its values at their ends.
    ``last`` also holds the cycle's start, the previous cycle's last step (for a slow
    unit's rate, the mean of its last step: groove 2's 557 g/h into the third land put
    that land's mean supply 0.55 % high, as if it were filling)."""
    return float(np.mean(cols[key][last][1:]))


def _g_per_h(cols, last, unit: str):
    """The mean over the last cycle of one of ``unit``'s rates [kg/s], in g/h, by name."""
    return lambda key: _mean(cols, f"{unit}.{key}", last) * 3.6e6


def summary(result) -> list[str]:
    """Lines describing the last cycle: peak pressures and their angles, blow-by."""
    cols = result["columns"]
    last, th = last_cycle(cols["CrankKinematics.theta"])
    lines = []
    for key, label in (("EngineCycle.p_cyl", "cylinder"), ("GasNetwork.p_crown", "crown land"),
                       ("GasNetwork.p_land2", "second land"), ("GasNetwork.p_land3", "third land")):
        if key in cols:
            i = int(np.argmax(cols[key][last]))
            lines.append(f"peak {label} pressure {cols[key][last][i] / 1e5:8.2f} bar at "
                         f"{th[i] % 720.0:6.1f} deg")
    if "GasNetwork.blowby_std" in cols:
        gap1 = cols["GasNetwork.mdot_gap1"][last]
        lines.append(f"blow-by {_mean(cols, 'GasNetwork.blowby_std', last) * 6e4:.2f} L/min "
                     f"(standard conditions), {_mean(cols, 'GasNetwork.blowby', last) * 3.6e6:.1f} g/h; "
                     f"reverse flow in the top ring gap over {np.mean(gap1[1:] < 0) * 720:.0f} deg")
    if "EngineCycle.imep" in cols:
        lines.append(f"IMEP {cols['EngineCycle.imep'][-1] / 1e5:.2f} bar")
    if "OilTransport.m_oil_land2" in cols:
        rate = _g_per_h(cols, last, "OilTransport")
        lines.append(f"second land: {cols['OilTransport.m_oil_land2'][-1] * 1e6:.4g} mg of oil, "
                     f"supplied {rate('mdot_supplied'):.4g} g/h, released {rate('mdot_release'):.4g} g/h, "
                     f"LOC through the top ring gap {rate('mdot_loc_gap1'):.4g} g/h")
    if "ThirdLand.m_oil_land3" in cols:
        rate = _g_per_h(cols, last, "ThirdLand")
        lines.append(f"third land: {cols['ThirdLand.m_oil_land3'][-1] * 1e6:.4g} mg of oil, "
                     f"supplied {rate('mdot_supplied'):.4g} g/h (second ring and second land), "
                     f"released {rate('mdot_release'):.4g} g/h, up onto the second land through "
                     f"the second ring gap {rate('mdot_up_gap2'):.4g} g/h and groove 2 "
                     f"{rate('mdot_up_groove2'):.4g} g/h")
    for unit, k, above, below in (("FirstGroove", 1, "the crown land", "land 2"),
                                  ("SecondGroove", 2, "land 2", "land 3"),
                                  ("ThirdGroove", 3, "land 3", "the crankcase")):
        if f"{unit}.m_oil_groove{k}" in cols:
            rate = _g_per_h(cols, last, unit)
            down = f"land{k + 1}" if k < 3 else "crankcase"
            lines.append(f"groove {k}: {cols[f'{unit}.m_oil_groove{k}'][-1] * 1e6:.4g} mg of oil "
                         f"({cols[f'{unit}.fill{k}'][-1]:.3g} of its free volume), out onto "
                         f"{above} {rate(f'mdot_to_land{k}'):.4g} g/h and {below} "
                         f"{rate(f'mdot_to_{down}'):.4g} g/h, of which ring pumping "
                         f"{rate(f'mdot_pumped{k}'):.4g} g/h")
    if "LinerVaporization.mdot_vap" in cols:
        vap = _g_per_h(cols, last, "LinerVaporization")
        lines.append(f"liner vaporization {vap('mdot_vap'):.4g} g/h (below the dry region "
                     f"{vap('mdot_vap_below'):.4g}, dry region {vap('mdot_vap_dry'):.4g})")
    return lines + _crown_lines(cols, last)


def _crown_lines(cols, last) -> list[str]:
    """The crown land's oil, and the LOC by the path it takes into the chamber."""
    if "CrownLand.m_oil_crown" not in cols:
        return []
    rate = _g_per_h(cols, last, "CrownLand")
    supplied, t = cols["CrownLand.m_supplied"][last], cols["time"][last]
    fed = (supplied[-1] - supplied[0]) / (t[-1] - t[0]) * 3.6e6 if t[-1] > t[0] else 0.0
    lines = [f"crown land: {cols['CrownLand.m_oil_crown'][-1] * 1e6:.4g} mg of oil, supplied "
             f"{fed:.4g} g/h (up-scraping, reverse flow"
             f"{', groove 1' if 'FirstGroove.m_oil_groove1' in cols else ''}), thrown off "
             f"{rate('mdot_throw_off'):.4g} "
             f"g/h, evaporated {rate('mdot_vap_crown'):.4g} g/h, blown into groove 1 "
             f"{rate('mdot_returned'):.4g} g/h"]
    if "LinerVaporization.mdot_vap" in cols:
        liner = _mean(cols, "LinerVaporization.mdot_vap", last) * 3.6e6
        crown = rate("mdot_throw_off") + rate("mdot_vap_crown")
        lines.append(f"LOC by path: {liner + crown:.4g} g/h = liner vaporization {liner:.4g} + "
                     f"crown land {crown:.4g} (throw-off and evaporation)")
    return lines


def _ring_panels(cols, last, th, axes):
    """Ring lift, minimum film and friction of the three rings (where those units ran)."""
    panels = (("RingDynamics.lift{i}", "m", "um", "ring lift [um]"),
              ("RingLinerLubrication.h_min{i}", "m", "um", "minimum film [um]"),
              ("RingLinerLubrication.F_fric{i}", "N/m", None, "friction [N/m]"))
    for ax, (pattern, unit, display, label) in zip(axes, panels):
        for i in (1, 2, 3):
            key = pattern.format(i=i)
            if key in cols:
                v = cols[key][last]
                ax.plot(th, _display(v, unit, display) if display else v, label=f"ring {i}")
        ax.set_ylabel(label)
        if ax.lines:
            ax.legend(loc="upper right", fontsize=8)


def plot_cycle(result, path, title="") -> Path:
    """Last cycle: cylinder and land pressures, piston motion, ring lift, minimum film,
    friction, and the oil film on the second land (24 sectors x 2 halves)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = result["columns"]
    last, th = last_cycle(cols["CrankKinematics.theta"])
    fig, axes = plt.subplots(6, 1, figsize=(8, 16))
    if "EngineCycle.p_cyl" in cols:
        axes[0].plot(th, _display(cols["EngineCycle.p_cyl"][last], "Pa", "bar"), label="cylinder")
        for vessel in ("crown", "land2", "land3"):
            key = f"GasNetwork.p_{vessel}"
            if key in cols:
                axes[0].plot(th, _display(cols[key][last], "Pa", "bar"), label=vessel)
        axes[0].set_yscale("log")
        axes[0].set_ylabel("pressure [bar]")
        axes[0].legend(loc="upper right")
    ax = axes[1]
    ax.plot(th, _display(cols["CrankKinematics.x_p"][last], "m", "mm"), label="x_p [mm]")
    ax.plot(th, cols["CrankKinematics.v_p"][last], label="v_p [m/s]")
    ax.set_ylabel("piston motion")
    ax.legend(loc="upper right")
    _ring_panels(cols, last, th, axes[2:5])
    ax = axes[5]
    if "OilTransport.h_upper1" in cols:
        sectors = [k for k in range(1, 25)]
        field = np.array([cols[f"OilTransport.h_{half}{k}"][last][-1] for half in ("upper", "lower")
                          for k in sectors]).reshape(2, 24) * 1e6
        im = ax.imshow(field, aspect="auto", extent=(0, 360, 1, 0), cmap="viridis")
        fig.colorbar(im, ax=ax, label="film [um]")
        ax.set_xlabel("circumferential position [deg] (second land at the end of the run)")
        ax.set_ylabel("land half")
    else:
        ax.set_visible(False)
    for a in axes[:5]:
        a.grid(True, alpha=0.3)
        a.set_xlim(th[0], th[-1])
        a.set_xlabel("crank angle [deg] (360 = firing TDC)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


def plot_loc(table, path, title="") -> Path:
    """LOC by mechanism (and, dashed, by the crown land's paths into the chamber) and oil
    on the second land against the cycle number."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    n = table["cycle [-]"]
    for mech in ("up_scraping", "reverse_flow", "vaporization", "total"):
        key = f"LOC_{mech} [g/h]"
        if key in table:
            axes[0].plot(n, table[key], label=mech.replace("_", " "))
    for label, key in (("crown land: throw-off", "crown_throw_off [g/h]"),
                       ("crown land: evaporation", "crown_vaporization [g/h]")):
        if key in table:
            axes[0].plot(n, table[key], "--", label=label)
    axes[0].set_ylabel("LOC [g/h]")
    axes[0].legend(loc="upper right")
    if "oil_land2 [mg]" in table:
        axes[1].plot(n, table["oil_land2 [mg]"])
    axes[1].set_ylabel("oil on the second land [mg]")
    axes[1].set_xlabel("cycle")
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)
