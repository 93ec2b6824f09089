"""The ring pack as an engineer draws it: one description that every unit's
parameters are derived from (``derive``).

A scenario file declares it in these sections (SI unit of each key in brackets; a
dimensional value is written with its unit, "95.4 mm"):

* ``[engine]``  bore, stroke, rod_length, pin_offset [m], compression_ratio, speed [rad/s]
* ``[piston]``  compression_height [m] (pin axis to crown; optional, checks the ring belt;
  PistonSecondaryMotion needs it), and for that unit (each optional, its defaults
  otherwise): mass (with rings), pin_mass [kg], inertia [kg m2] (about the CG, around the
  pin axis), cg_height, cg_offset (toward thrust), skirt_top, skirt_bottom, skirt_apex
  (heights above the pin axis), clearance (radial, at the apex), drop_top, drop_bottom
  (the barrel's) [m], skirt_arc [deg] (half-angle of each skirt pad)
* ``[ring1]`` ``[ring2]`` (compression rings), ``[ring3]`` (oil control ring): height,
  radial width, cold end_gap (closed in the bore at 20 degC), gap_depth (radial extent of
  the gap's flow passage) [m], tangential_force [N] or free_gap [m], youngs_modulus [Pa],
  density [kg/m3], thermal_expansion [1/K], pretwist [rad]; rings 1-2 the running face:
  face_width, face_radius (barrel), face_offset (barrel minimum below the face centre)
  [m]; ring 3 its two lands: land_width, land_radius, land_pitch (between their centres;
  default height - land_width, the lands flush with the ring's flanks) [m]
* ``[groove1..3]``  width (axial), depth (radial, below the land) [m]
* ``[land1..3]``  height, clearance (radial, to the liner), chamfer [m], temperature [K];
  land 1 is the top (crown) land, land i sits above groove i
* ``[liner]``  T_top (at the top ring's TDC), T_bottom (at the oil ring's BDC) [K],
  thermal_expansion [1/K], and ``[[liner.distortion]]`` terms: order, amplitude [m],
  phase [deg] from the thrust side (at most 4)
* ``[oil]``  nu40, nu100 [m2/s], rho40 [kg/m3], alpha0 [1/Pa], species (the pseudo-species
  the liner evaporates) and their mole fractions in fresh oil
* ``[gaps]``  ring1, ring2, ring3: gap positions [deg] from the thrust side
* ``[drain]``  area [m2] of the oil control ring's drain holes

Defaults exist only where a value is a material or a class constant (cast-iron rings,
the SAE 10W40 of seed 003 Table 2); every geometric fact is the scenario's to state.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .values import ScenarioError, check_keys, integer, quantity, text

REQUIRED = object()
OPTIONAL = None


@dataclass(frozen=True)
class Key:
    unit: str | None
    default: object = REQUIRED
    lo: float = -math.inf
    hi: float = math.inf


_L = dict(lo=0.0, hi=1.0)  # a length on a ring-pack drawing [m]
_T = dict(lo=200.0, hi=800.0)  # a temperature in the ring belt [K]
_RING = {
    "height": Key("m", **_L), "width": Key("m", **_L), "end_gap": Key("m", **_L),
    "gap_depth": Key("m", **_L),
    "tangential_force": Key("N", OPTIONAL, lo=0.0, hi=1e4),
    "free_gap": Key("m", OPTIONAL, **_L),
    # grey/alloyed cast iron rings (seed 002 Table 2 class; Mahle, Pistons and engine testing)
    "youngs_modulus": Key("Pa", 1.15e11, lo=1e9, hi=5e11),
    "density": Key("kg/m3", 7300.0, lo=1000.0, hi=2e4),
    "thermal_expansion": Key("1/K", 11.5e-6, lo=0.0, hi=1e-4),
    "pretwist": Key("rad", 0.0, lo=-0.1, hi=0.1),
}
_FACE = {"face_width": Key("m", **_L), "face_radius": Key("m", lo=1e-4, hi=10.0),
         "face_offset": Key("m", 0.0, lo=-0.01, hi=0.01)}
_OCR = {"land_width": Key("m", **_L), "land_radius": Key("m", 0.02, lo=1e-4, hi=10.0),
        "land_pitch": Key("m", OPTIONAL, **_L)}
_LAND = {"height": Key("m", **_L), "clearance": Key("m", **_L), "chamfer": Key("m", **_L),
         "temperature": Key("K", **_T)}

SCHEMA = {
    "engine": {"bore": Key("m", lo=0.01, hi=1.0), "stroke": Key("m", lo=0.01, hi=2.0),
               "rod_length": Key("m", lo=0.01, hi=5.0), "pin_offset": Key("m", 0.0, lo=-0.05, hi=0.05),
               "compression_ratio": Key(None, lo=1.5, hi=40.0),
               "speed": Key("rad/s", lo=1.0, hi=2000.0)},
    "piston": {"compression_height": Key("m", OPTIONAL, **_L),
               "mass": Key("kg", OPTIONAL, lo=1e-3, hi=1e3), "pin_mass": Key("kg", OPTIONAL, lo=0.0, hi=1e3),
               "inertia": Key("kg.m2", OPTIONAL, lo=1e-8, hi=1e3),
               **{k: Key("m", OPTIONAL, lo=-1.0, hi=1.0) for k in (
                   "cg_height", "cg_offset", "skirt_top", "skirt_bottom", "skirt_apex")},
               "clearance": Key("m", OPTIONAL, lo=1e-7, hi=1e-3),
               "drop_top": Key("m", OPTIONAL, lo=0.0, hi=1e-3), "drop_bottom": Key("m", OPTIONAL, lo=0.0, hi=1e-3),
               "skirt_arc": Key("deg", OPTIONAL, lo=1.0, hi=89.0)},
    "ring1": {**_RING, **_FACE}, "ring2": {**_RING, **_FACE}, "ring3": {**_RING, **_OCR},
    **{f"groove{i}": {"width": Key("m", **_L), "depth": Key("m", **_L)} for i in (1, 2, 3)},
    **{f"land{i}": dict(_LAND) for i in (1, 2, 3)},
    "liner": {"T_top": Key("K", **_T), "T_bottom": Key("K", **_T),
              # cast-iron liner (Mahle, Pistons and engine testing: grey cast iron 10-12e-6 1/K)
              "thermal_expansion": Key("1/K", 11.0e-6, lo=0.0, hi=1e-4)},
    # SAE 10W40 of seed 003 Table 2; nu100 the middle of SAE J300's 40 grade (physics.oil)
    "oil": {"nu40": Key("m2/s", 91.057e-6, lo=1e-7, hi=1e-2), "nu100": Key("m2/s", 14.0e-6, lo=1e-7, hi=1e-2),
            "rho40": Key("kg/m3", 866.0, lo=500.0, hi=1500.0),
            "alpha0": Key("1/Pa", 1e-8, lo=0.0, hi=1e-6)},
    "gaps": {f"ring{i}": Key("deg", lo=0.0, hi=360.0) for i in (1, 2, 3)},
    "drain": {"area": Key("m2", lo=0.0, hi=0.01)},
}
#: pseudo-species of a fresh oil (n-alkanes C22-C36, seed 000 §3.5) and mole fractions
DEFAULT_SPECIES = ("docosane", "tetracosane", "hexacosane", "octacosane", "dotriacontane",
                   "hexatriacontane")
DEFAULT_FRACTIONS = (0.02, 0.08, 0.25, 0.30, 0.25, 0.10)
_DISTORTION = {"order": None, "amplitude": Key("m", lo=0.0, hi=1e-3),
               "phase": Key("deg", 0.0, lo=-360.0, hi=360.0)}


@dataclass
class Description:
    """The ring pack in SI: ``values[section][key]``, the bore distortion terms, the oil's
    species; ``source`` names the file for messages."""

    values: dict
    distortion: list = field(default_factory=list)  # [(order, amplitude [m], phase [deg])]
    species: tuple = DEFAULT_SPECIES
    fractions: tuple = DEFAULT_FRACTIONS
    source: str = "scenario"

    def __getitem__(self, section):
        return self.values[section]


def _section(data, name, source):
    schema = SCHEMA[name]
    table = data.get(name, {})
    extra = {"oil": ("species", "fractions"), "liner": ("distortion",)}.get(name, ())
    check_keys(table, [*schema, *extra], f"{source}: [{name}]")
    out = {}
    for key, spec in schema.items():
        where = f"{source}: [{name}] {key}"
        if key in table:
            out[key] = quantity(table[key], spec.unit, where, lo=spec.lo, hi=spec.hi)
        elif spec.default is REQUIRED:
            raise ScenarioError(f"{source}: [{name}] {key} is missing (the ring-pack description "
                                f"needs it; unit {spec.unit or '1'})")
        else:
            out[key] = spec.default
    return out


def _distortion(terms, source):
    if not isinstance(terms, list) or len(terms) > 4:
        raise ScenarioError(f"{source}: [liner] distortion = {terms!r} must be a list of at most "
                            f"4 tables [[liner.distortion]] (order, amplitude, phase)")
    out = []
    for k, term in enumerate(terms, 1):
        where = f"{source}: [[liner.distortion]] term {k}"
        check_keys(term, list(_DISTORTION), where)
        if "order" not in term or "amplitude" not in term:
            raise ScenarioError(f"{where}: order and amplitude are required")
        out.append((integer(term["order"], f"{where} order", lo=2, hi=12),
                    quantity(term["amplitude"], "m", f"{where} amplitude", lo=0.0, hi=1e-3),
                    quantity(term.get("phase", "0 deg"), "deg", f"{where} phase", lo=-360.0, hi=360.0)))
    return out


def _oil_species(table, source):
    species = table.get("species", list(DEFAULT_SPECIES))
    fractions = table.get("fractions", list(DEFAULT_FRACTIONS) if "species" not in table else None)
    if not isinstance(species, list) or not 1 <= len(species) <= 6:
        raise ScenarioError(f"{source}: [oil] species = {species!r} must be a list of 1 to 6 names")
    names = [text(s, f"{source}: [oil] species").strip().lower() for s in species]
    if len(set(names)) != len(names):
        raise ScenarioError(f"{source}: [oil] species = {species!r} names a species twice")
    if not isinstance(fractions, list) or len(fractions) != len(names):
        raise ScenarioError(f"{source}: [oil] fractions = {fractions!r} must give one mole fraction "
                            f"per species ({len(names)})")
    x = [quantity(v, None, f"{source}: [oil] fractions", lo=0.0, hi=1.0) for v in fractions]
    if abs(sum(x) - 1.0) > 1e-6:
        raise ScenarioError(f"{source}: [oil] fractions = {fractions!r} sum to {sum(x):.6g}, not 1")
    return tuple(names), tuple(x)


def from_toml(data: dict, source: str) -> Description:
    """The description in a scenario's tables; refuses an unknown key, a missing or
    malformed value and a description that contradicts itself."""
    values = {name: _section(data, name, source) for name in SCHEMA}
    species, fractions = _oil_species(data.get("oil", {}), source)
    desc = Description(values, _distortion(data.get("liner", {}).get("distortion", []), source),
                       species, fractions, source)
    problems = contradictions(desc)
    if problems:
        raise ScenarioError(f"{source}: {problems[0]}")
    return desc


def _mm(x):
    return f"{x * 1e3:.4g} mm"


def contradictions(d: Description) -> list[str]:
    """What in the description cannot be built, each naming both values."""
    out = []
    for i in (1, 2, 3):
        ring, groove, land = d[f"ring{i}"], d[f"groove{i}"], d[f"land{i}"]
        if not ring["height"] < groove["width"]:
            out.append(f"[ring{i}] height = {_mm(ring['height'])} does not fit [groove{i}] width = "
                       f"{_mm(groove['width'])}: the ring needs an axial clearance")
        if not ring["width"] < groove["depth"] + land["clearance"]:
            out.append(f"[ring{i}] width = {_mm(ring['width'])} bottoms in its groove: [groove{i}] "
                       f"depth = {_mm(groove['depth'])} + [land{i}] clearance = "
                       f"{_mm(land['clearance'])} must exceed it")
        if (ring["tangential_force"] is None) == (ring["free_gap"] is None):
            out.append(f"[ring{i}] needs exactly one of tangential_force and free_gap")
        elif ring["free_gap"] is not None and not ring["free_gap"] > ring["end_gap"]:
            out.append(f"[ring{i}] free_gap = {_mm(ring['free_gap'])} must exceed end_gap = "
                       f"{_mm(ring['end_gap'])}")
        s_hot = hot_end_gap(d, i)
        if not s_hot > 0.0:
            out.append(f"[ring{i}] end_gap = {_mm(ring['end_gap'])} closes hot (ends butt, "
                       f"{_mm(s_hot)}) with [land{i}] temperature = {land['temperature']:g} K and the "
                       f"liner at {liner_at_rings(d):g} K")
    for i in (1, 2):
        r = d[f"ring{i}"]
        if not r["face_width"] <= r["height"]:
            out.append(f"[ring{i}] face_width = {_mm(r['face_width'])} exceeds its height = {_mm(r['height'])}")
        if not abs(r["face_offset"]) < 0.5 * r["face_width"]:
            out.append(f"[ring{i}] face_offset = {_mm(r['face_offset'])} puts the barrel minimum off "
                       f"the face (face_width = {_mm(r['face_width'])})")
    ocr = d["ring3"]
    if not 2.0 * ocr["land_width"] < ocr["height"]:
        out.append(f"[ring3] two lands of land_width = {_mm(ocr['land_width'])} do not fit its "
                   f"height = {_mm(ocr['height'])}")
    elif not ocr["land_width"] < land_pitch(d) <= ocr["height"] - ocr["land_width"]:
        out.append(f"[ring3] land_pitch = {_mm(land_pitch(d))} must exceed land_width = "
                   f"{_mm(ocr['land_width'])} and keep both lands on the ring: at most height - "
                   f"land_width = {_mm(ocr['height'] - ocr['land_width'])}")
    belt = ring_belt_height(d)
    ch = d["piston"]["compression_height"]
    if ch is not None and not belt < ch:
        out.append(f"the ring belt (lands 1-3 and grooves 1-3) = {_mm(belt)} does not fit "
                   f"[piston] compression_height = {_mm(ch)}")
    if not 2.0 * max(d[f"groove{i}"]["depth"] + d[f"land{i}"]["clearance"] for i in (1, 2, 3)) < d["engine"]["bore"]:
        out.append(f"groove depths do not fit [engine] bore = {_mm(d['engine']['bore'])}")
    if not d["oil"]["nu100"] < d["oil"]["nu40"]:
        out.append(f"[oil] nu100 = {d['oil']['nu100']:g} m2/s must be below nu40 = "
                   f"{d['oil']['nu40']:g} m2/s")
    alphas = {d[f"ring{i}"]["thermal_expansion"] for i in (1, 2, 3)}
    if len(alphas) > 1:
        out.append(f"rings of different thermal_expansion {sorted(alphas)}: the gas network takes one "
                   f"value for the ring pack")
    return out


# --- geometry every unit shares (z downward from the top ring's upper flank, DESIGN.md) ---


def land_pitch(d: Description) -> float:
    """Axial distance between the oil control ring's land centres [m]: as stated, else the
    lands flush with its flanks, where a twin-land ring's section has them."""
    ocr = d["ring3"]
    return ocr["land_pitch"] if ocr["land_pitch"] is not None else ocr["height"] - ocr["land_width"]


def ring_belt_height(d: Description) -> float:
    return sum(d[f"land{i}"]["height"] + d[f"groove{i}"]["width"] for i in (1, 2, 3))


def groove_lower_flank(d: Description, i: int) -> float:
    """z of groove i's lower flank [m]; the top ring seated on it has its upper flank at 0."""
    z = d["ring1"]["height"]
    for k in range(2, i + 1):
        z += d[f"land{k}"]["height"] + d[f"groove{k}"]["width"]
    return z


def ring_centre(d: Description, i: int) -> float:
    """z of ring i's axial centre, seated on its lower flank [m] (the face centre)."""
    return groove_lower_flank(d, i) - 0.5 * d[f"ring{i}"]["height"]


def liner_temperature(d: Description, z: float) -> float:
    """Liner temperature [K], linear from T_top at z = 0 to T_bottom at the oil ring's BDC."""
    z_bdc = ring_centre(d, 3) + d["engine"]["stroke"]
    return d["liner"]["T_top"] + (d["liner"]["T_bottom"] - d["liner"]["T_top"]) * z / z_bdc


def liner_at_rings(d: Description) -> float:
    """Mean liner temperature over the top ring's travel [K] (the gas network's T_liner)."""
    return 0.5 * (d["liner"]["T_top"] + liner_temperature(d, d["engine"]["stroke"]))


T_COLD = 293.15  # [K] end gaps are measured closed in a gauge ring at 20 degC


def hot_end_gap(d: Description, i: int) -> float:
    """End gap of ring i at running temperature [m]: the bore grows with the liner, the
    ring at the mean of its land's and the liner's temperature,
    s = s0 + pi B (a_bore (T_liner - T0) - a_ring (T_ring - T0)) (the gas network's
    relation, physics.gas_network.hot_end_gap)."""
    ring, T_liner = d[f"ring{i}"], liner_at_rings(d)
    T_ring = 0.5 * (d[f"land{i}"]["temperature"] + T_liner)
    return ring["end_gap"] + math.pi * d["engine"]["bore"] * (
        d["liner"]["thermal_expansion"] * (T_liner - T_COLD)
        - ring["thermal_expansion"] * (T_ring - T_COLD))
