"""Each unit's parameter set derived from the ring-pack description, in one place.

Where two units take the same fact, both get it from here: the axial clearances
(groove width - ring height), the ring positions on the liner (``z_ring*``, ``z_ocr``),
the hot end gaps, the liner temperatures each unit's liner needs, the second land's
geometry.  The values are SI, keyed by the FMU variable names.
"""
from __future__ import annotations

import numpy as np

from ..physics import oil as oil_props
from .description import (T_COLD, Description, hot_end_gap, land_pitch, liner_at_rings,
                          liner_temperature, ring_centre)
from .values import ScenarioError

_KINEMATICS = ("bore", "stroke", "rod_length", "pin_offset", "compression_ratio")


def _oil(d: Description) -> dict:
    return {k: d["oil"][k] for k in ("nu40", "nu100", "rho40", "alpha0")}


def flank_viscosity(d: Description) -> float:
    """Dynamic viscosity of the oil on the groove flanks [Pa s]: the oil of the description
    (physics.oil, seed 003 Eq. 4-7) at the mean temperature of the three lands."""
    oil = oil_props.from_viscosity_grades(**_oil(d))
    T = float(np.mean([d[f"land{i}"]["temperature"] for i in (1, 2, 3)]))
    return float(oil_props.viscosity(oil, T))


def gas_network(d: Description) -> dict:
    p = {"bore": d["engine"]["bore"], "drain_area": d["drain"]["area"], "omega": d["engine"]["speed"],
         "alpha_ring": d["ring1"]["thermal_expansion"], "alpha_bore": d["liner"]["thermal_expansion"],
         "T_liner": liner_at_rings(d), "T_ref": T_COLD}
    for i in (1, 2, 3):
        ring, groove, land = d[f"ring{i}"], d[f"groove{i}"], d[f"land{i}"]
        p.update({f"h_land{i}": land["height"], f"c_land{i}": land["clearance"],
                  f"chamfer{i}": land["chamfer"], f"T_land{i}": land["temperature"],
                  f"height{i}": ring["height"], f"width{i}": ring["width"],
                  f"clearance{i}": groove["width"] - ring["height"],
                  f"groove_depth{i}": groove["depth"], f"end_gap{i}": ring["end_gap"],
                  f"gap_depth{i}": ring["gap_depth"]})
    return p


def ring_dynamics(d: Description) -> dict:
    p = {"bore": d["engine"]["bore"], "flank_viscosity": flank_viscosity(d)}
    for i in (1, 2, 3):
        ring, groove = d[f"ring{i}"], d[f"groove{i}"]
        p.update({f"height{i}": ring["height"], f"width{i}": ring["width"],
                  f"groove_width{i}": groove["width"], f"groove_depth{i}": groove["depth"],
                  f"c_land{i}": d[f"land{i}"]["clearance"], f"end_gap{i}": ring["end_gap"],
                  f"running_gap{i}": hot_end_gap(d, i),
                  f"youngs_modulus{i}": ring["youngs_modulus"], f"density{i}": ring["density"],
                  f"pretwist{i}": ring["pretwist"], f"phi_gap{i}": d["gaps"][f"ring{i}"],
                  # the film's load acts near the barrel minimum (symmetric parabolic face)
                  f"load_offset{i}": ring.get("face_offset", 0.0),
                  **({f"face_radius{i}": ring["face_radius"]} if i < 3 else {"land_pitch3": land_pitch(d)}),
                  f"free_gap{i}": ring["free_gap"] or 0.0})
        if ring["tangential_force"] is not None:
            p[f"tangential_force{i}"] = ring["tangential_force"]
    for k in range(1, 5):  # unused terms have no amplitude
        order, amp, phase = (d.distortion[k - 1] if k <= len(d.distortion) else (k + 1, 0.0, 0.0))
        p.update({f"dist_order{k}": order, f"dist_amp{k}": amp, f"dist_phase{k}": phase})
    return p


def ring_liner_lubrication(d: Description) -> dict:
    p = {"bore": d["engine"]["bore"], "stroke": d["engine"]["stroke"], **_oil(d),
         "T_liner_top": d["liner"]["T_top"], "T_liner_bottom": d["liner"]["T_bottom"],
         "ocr_land_width": d["ring3"]["land_width"], "ocr_land_radius": d["ring3"]["land_radius"],
         "ocr_land_pitch": land_pitch(d),
         # the streak behind the oil ring is as wide as its gap is open, and runs at it
         "streak_width": hot_end_gap(d, 3), "phi_gap3": d["gaps"]["ring3"]}
    for i in (1, 2, 3):
        p[f"z_ring{i}"] = ring_centre(d, i)
    for i in (1, 2):
        ring = d[f"ring{i}"]
        p.update({f"face_width{i}": ring["face_width"], f"face_radius{i}": ring["face_radius"],
                  f"face_offset{i}": ring["face_offset"]})
    return p


def _land_oil(d: Description, k: int, own: str) -> dict:
    """The oil-transport unit of land k (between rings k - 1 and k); ``own``: the suffix
    of the names two lands' units would share for different facts (chamfers, oil)."""
    land = d[f"land{k}"]
    return {"bore": d["engine"]["bore"], f"h_land{k}": land["height"],
            f"c_land{k}": land["clearance"], f"chamfer_top{own}": land["chamfer"],
            f"chamfer_bottom{own}": land["chamfer"], f"gap_width{k - 1}": hot_end_gap(d, k - 1),
            f"gap_width{k}": hot_end_gap(d, k), "streak_width": hot_end_gap(d, 3),
            f"clearance{k}": d[f"groove{k}"]["width"] - d[f"ring{k}"]["height"], **_oil(d),
            # the oil on the land is at the land's temperature (the input's 460 K default
            # moved the seed 004 land's oil, stated at 440 K, as a 23 % thinner oil)
            f"T_oil{own}": land["temperature"],
            # the land's gaps and the streak's supply sit where the rings' gaps are
            f"phi_gap{k - 1}": d["gaps"][f"ring{k - 1}"], f"phi_gap{k}": d["gaps"][f"ring{k}"],
            "phi_supply": d["gaps"]["ring3"],
            # a settle takes the inputs of the last cycle at the engine's speed
            "omega": d["engine"]["speed"]}


def oil_transport(d: Description) -> dict:
    return _land_oil(d, 2, "")


def third_land(d: Description) -> dict:
    return _land_oil(d, 3, "3")


def _groove_oil(d: Description, k: int) -> dict:
    """The oil unit of groove k: its ring and groove, the land above's clearance, the oil
    at the lands' temperature around it (groove 3: the third land's, the skirt below has
    none stated)."""
    ring, groove = d[f"ring{k}"], d[f"groove{k}"]
    lands = [d[f"land{i}"]["temperature"] for i in (k, k + 1) if i <= 3]
    return {"bore": d["engine"]["bore"], f"groove_width{k}": groove["width"],
            f"groove_depth{k}": groove["depth"], f"height{k}": ring["height"],
            f"width{k}": ring["width"], f"c_land{k}": d[f"land{k}"]["clearance"], **_oil(d),
            f"T_groove{k}": sum(lands) / len(lands), "omega": d["engine"]["speed"]}


def _species(d: Description) -> dict:
    p = {"species": ", ".join(d.species)}
    p.update({f"x{k}": d.fractions[k - 1] if k <= len(d.fractions) else 0.0 for k in range(1, 7)})
    return p


def crown_land(d: Description) -> dict:
    land = d["land1"]
    return {"bore": d["engine"]["bore"], "h_land1": land["height"], "c_land1": land["clearance"],
            "T_land1": land["temperature"], **_oil(d), **_species(d),
            # a settle and the cycle means take the engine's cycle
            "omega": d["engine"]["speed"]}


def liner_vaporization(d: Description) -> dict:
    stroke = d["engine"]["stroke"]
    p = {"bore": d["engine"]["bore"], "stroke": stroke, "z_ocr": ring_centre(d, 3), **_oil(d),
         # the engine's speed sets the cycle its per-cycle mean is taken over
         "omega": d["engine"]["speed"],
         "T_liner_top": d["liner"]["T_top"], "T_liner_bdc1": liner_temperature(d, stroke),
         "phi_gap1": d["gaps"]["ring1"], **_species(d)}
    return p


#: [piston] key -> PistonSecondaryMotion's parameter (a key left out keeps the unit's default)
_PISTON = {"mass": "m_piston", "pin_mass": "m_pin", "inertia": "I_piston", "cg_height": "cg_height",
           "cg_offset": "cg_offset", "skirt_top": "skirt_top", "skirt_bottom": "skirt_bottom",
           "skirt_apex": "apex", "clearance": "clearance", "drop_top": "drop_top",
           "drop_bottom": "drop_bottom"}


def piston_secondary_motion(d: Description) -> dict:
    """The piston around the ring pack: the grooves' heights above the pin from the
    compression height, the film's oil at the mean of the third land's temperature and the
    liner's at the skirt's mid-stroke (the skirt runs below the oil ring, between them)."""
    piston = d["piston"]
    ch = piston["compression_height"]
    if ch is None:
        raise ScenarioError(f"{d.source}: [piston] compression_height is missing (PistonSecondaryMotion "
                            f"places the ring grooves above the pin from it; unit m)")
    crown = d["ring1"]["height"] - d["groove1"]["width"] - d["land1"]["height"]  # z of the crown
    p = {"bore": d["engine"]["bore"], "pin_offset": d["engine"]["pin_offset"], **_oil(d),
         **{f"y_ring{i}": ch - (ring_centre(d, i) - crown) for i in (1, 2, 3)},
         "T_skirt": 0.5 * (d["land3"]["temperature"]
                           + liner_temperature(d, ring_centre(d, 3) + 0.5 * d["engine"]["stroke"]))}
    p.update({var: piston[key] for key, var in _PISTON.items() if piston[key] is not None})
    if piston["skirt_arc"] is not None:
        p["skirt_arc"] = float(np.radians(piston["skirt_arc"]))
    return p


#: unit -> its parameters from the description; units not named take none
DERIVED = {
    "CrankKinematics": lambda d: {**{k: d["engine"][k] for k in _KINEMATICS}, "omega": d["engine"]["speed"]},
    "EngineCycle": lambda d: {**{k: d["engine"][k] for k in _KINEMATICS}, "speed": d["engine"]["speed"]},
    "GasNetwork": gas_network,
    "RingDynamics": ring_dynamics,
    "RingLinerLubrication": ring_liner_lubrication,
    "OilTransport": oil_transport,
    "ThirdLand": third_land,
    "FirstGroove": lambda d: _groove_oil(d, 1),
    "SecondGroove": lambda d: _groove_oil(d, 2),
    "ThirdGroove": lambda d: _groove_oil(d, 3),
    "CrownLand": crown_land,
    "LinerVaporization": liner_vaporization,
    "Crankshaft": lambda d: {"bore": d["engine"]["bore"]},
    "PistonSecondaryMotion": piston_secondary_motion,
}


def unit_parameters(d: Description, units) -> dict:
    """{unit: {variable: SI value}} for the ringfmu units among ``units``."""
    return {u: DERIVED[u](d) for u in units if u in DERIVED}
