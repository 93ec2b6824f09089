"""The ring pack's system, as data: its default units, how they are coupled, which of
them step slowly, and what a run reports per cycle (the master takes all of it from the
scenario and the .ssp, and knows nothing of the ring pack itself)."""

#: the units a scenario runs unless its [system] units says otherwise, in coupling order
DEFAULT_SYSTEM = ("CrankKinematics", "EngineCycle", "GasNetwork", "RingDynamics",
                  "RingLinerLubrication", "OilTransport", "CrownLand", "LinerVaporization")
#: units that may step slower than the crank-angle step and take replayed inputs
SLOW_UNITS = ("OilTransport", "ThirdLand", "FirstGroove", "SecondGroove", "ThirdGroove",
              "CrownLand", "LinerVaporization")
#: the coupling of the present units: (source unit, output, target unit, input)
CONNECTIONS = (
    ("CrankKinematics", "theta", "EngineCycle", "theta"),
    ("EngineCycle", "p_cyl", "GasNetwork", "p_cyl"),
    ("EngineCycle", "T_gas", "GasNetwork", "T_cyl"),
    ("CrankKinematics", "a_p", "RingDynamics", "a_p"),
    *((("GasNetwork", f"p_{side}{i}", "RingDynamics", f"p_{side}{i}")
       for i in (1, 2, 3) for side in ("above", "below", "behind"))),
    # ring positions go back to the gas network: it uses them one step later (Gauss-Seidel)
    *((("RingDynamics", f"{q}{i}", "GasNetwork", f"{q}{i}") for i in (1, 2, 3)
       for q in ("lift", "twist"))),
    ("CrankKinematics", "x_p", "RingLinerLubrication", "x_p"),
    ("CrankKinematics", "v_p", "RingLinerLubrication", "v_p"),
    *((("RingDynamics", f"F_radial{i}", "RingLinerLubrication", f"F_radial{i}") for i in (1, 2, 3))),
    *((("RingDynamics", f"twist{i}", "RingLinerLubrication", f"twist{i}") for i in (1, 2, 3))),
    *((("GasNetwork", f"p_{side}{i}", "RingLinerLubrication", f"p_{side}{i}")
       for i in (1, 2, 3) for side in ("above", "below"))),
    *((("RingDynamics", f"{q}_ocr{i}", "RingLinerLubrication", f"{q}_ocr{i}") for i in (1, 2)
       for q in ("q", "clearance", "open", "flex"))),
    # friction, and where the face load acts, go back to the ring dynamics one step later
    *((("RingLinerLubrication", f"F_fric{i}", "RingDynamics", f"F_fric{i}") for i in (1, 2, 3))),
    *((("RingLinerLubrication", f"load_shift{i}", "RingDynamics", f"load_shift{i}") for i in (1, 2, 3))),
    # the oil control ring's two lands: the twist their films balance at, and how stiffly
    *((("RingLinerLubrication", q, "RingDynamics", q) for q in (
        "twist_neutral3", "twist_stiffness_above3", "twist_stiffness_below3"))),
    # the second land: gas from the network, oil the top ring scrapes down onto it
    *((("GasNetwork", q, "OilTransport", q) for q in (
        "mdot_gap1", "mdot_gap2", "mdot_lower1", "mdot_upper2", "p_crown", "p_land2", "T_gas_land2"))),
    ("CrankKinematics", "a_p", "OilTransport", "a_p"),
    ("RingDynamics", "lift2", "OilTransport", "lift2"),
    ("RingLinerLubrication", "mdot_to_land2", "OilTransport", "mdot_supply"),
    ("RingLinerLubrication", "mdot_to_land2_streak", "OilTransport", "mdot_supply_streak"),
    # the third land (a scenario that lists ThirdLand): gas from the network, the second
    # ring's down-scraping and the second land's oil through the second ring gap onto it;
    # what the gas carries up that gap, and through groove 2, comes onto the second land
    *((("GasNetwork", q, "ThirdLand", q) for q in (
        "mdot_gap2", "mdot_gap3", "mdot_lower2", "mdot_upper3", "p_land2", "p_land3", "T_gas_land3"))),
    ("CrankKinematics", "a_p", "ThirdLand", "a_p"),
    ("RingDynamics", "lift3", "ThirdLand", "lift3"),
    ("RingLinerLubrication", "mdot_to_land3", "ThirdLand", "mdot_supply"),
    ("RingLinerLubrication", "mdot_to_land3_streak", "ThirdLand", "mdot_supply_streak"),
    ("OilTransport", "mdot_release_gap2", "ThirdLand", "mdot_from_gap2"),
    ("ThirdLand", "mdot_up_gap2", "OilTransport", "mdot_from_gap2"),
    ("ThirdLand", "mdot_up_groove2", "OilTransport", "mdot_from_groove2"),
    # groove 2's oil (a scenario that lists SecondGroove): in from both lands, squeezed out
    # by the ring and dragged out by the gas onto both
    ("CrankKinematics", "a_p", "SecondGroove", "a_p"),
    ("RingDynamics", "lift2", "SecondGroove", "lift2"),
    *((("GasNetwork", q, "SecondGroove", q) for q in ("mdot_upper2", "mdot_lower2", "p_behind2"))),
    ("GasNetwork", "T_gas_land2", "SecondGroove", "T_gas"),
    ("OilTransport", "mdot_release_groove2", "SecondGroove", "mdot_from_land2"),
    ("ThirdLand", "mdot_up_groove2", "SecondGroove", "mdot_from_land3"),
    ("SecondGroove", "mdot_to_land2", "OilTransport", "mdot_from_groove2"),
    ("SecondGroove", "mdot_to_land3", "ThirdLand", "mdot_from_groove2"),
    # groove 1's oil (FirstGroove): what the crown land blows down, back up onto its foot or
    # down onto the second land's top
    ("CrankKinematics", "a_p", "FirstGroove", "a_p"),
    ("RingDynamics", "lift1", "FirstGroove", "lift1"),
    *((("GasNetwork", q, "FirstGroove", q) for q in ("mdot_upper1", "mdot_lower1", "p_behind1"))),
    ("GasNetwork", "T_gas_crown", "FirstGroove", "T_gas"),
    ("CrownLand", "mdot_returned", "FirstGroove", "mdot_from_land1"),
    ("FirstGroove", "mdot_to_land1", "CrownLand", "mdot_from_groove1"),
    ("FirstGroove", "mdot_to_land2", "OilTransport", "mdot_from_groove1"),
    # groove 3's oil (ThirdGroove): the third land's release in, pumped and dragged back up
    # onto it, the rest to the crankcase under the oil ring and through the drain holes
    ("CrankKinematics", "a_p", "ThirdGroove", "a_p"),
    ("RingDynamics", "lift3", "ThirdGroove", "lift3"),
    *((("GasNetwork", q, "ThirdGroove", q) for q in ("mdot_upper3", "mdot_lower3", "mdot_drain",
                                                      "p_behind3"))),
    ("GasNetwork", "T_gas_land3", "ThirdGroove", "T_gas"),
    ("ThirdLand", "mdot_release_groove3", "ThirdGroove", "mdot_from_land3"),
    ("ThirdGroove", "mdot_to_land3", "ThirdLand", "mdot_from_groove3"),
    # the crown land: what the top ring scrapes up and the reverse gas carries up its gap,
    # moved by the crevice's gas and the piston's inertia
    ("CrankKinematics", "a_p", "CrownLand", "a_p"),
    *((("GasNetwork", q, "CrownLand", q) for q in (
        "mdot_topland", "mdot_gap1", "mdot_upper1", "p_crown", "T_gas_crown"))),
    ("RingLinerLubrication", "mdot_to_crown", "CrownLand", "mdot_up_scrape"),
    ("OilTransport", "mdot_loc_gap1", "CrownLand", "mdot_reverse_oil"),
    # evaporation from the exposed liner: the cylinder gas, the film the rings leave
    ("EngineCycle", "p_cyl", "LinerVaporization", "p_cyl"),
    ("EngineCycle", "T_gas", "LinerVaporization", "T_gas"),
    ("EngineCycle", "w_gas", "LinerVaporization", "w_gas"),
    ("CrankKinematics", "x_p", "LinerVaporization", "x_p"),
    *((("RingLinerLubrication", f"h_liner{k}", "LinerVaporization", f"h_liner{k}") for k in range(1, 9))),
    # the engine around the ring pack (when a scenario includes the Crankshaft): the gas
    # torque and the rings' friction set the speed the crank turns at
    ("Crankshaft", "omega", "CrankKinematics", "omega"),
    ("EngineCycle", "p_cyl", "Crankshaft", "p_cyl"),
    ("CrankKinematics", "v_p", "Crankshaft", "v_p"),
    *((("RingLinerLubrication", f"P_fric{i}", "Crankshaft", f"P_fric{i}") for i in (1, 2, 3))),
    # the piston's secondary motion (a scenario that lists PistonSecondaryMotion): the gas
    # force, the rod's angle, the primary motion and the rings' friction through their grooves
    ("EngineCycle", "p_cyl", "PistonSecondaryMotion", "p_cyl"),
    ("CrankKinematics", "a_p", "PistonSecondaryMotion", "a_p"),
    ("CrankKinematics", "v_p", "PistonSecondaryMotion", "v_p"),
    ("CrankKinematics", "beta", "PistonSecondaryMotion", "beta_rod"),
    *((("RingLinerLubrication", f"F_fric{i}", "PistonSecondaryMotion", f"F_fric{i}") for i in (1, 2, 3))),
    # its tilt turns the groove flanks, and the rings on them, where the streak runs (one
    # step later, Gauss-Seidel)
    ("PistonSecondaryMotion", "tilt", "RingLinerLubrication", "tilt"),
)

#: connections a present unit takes the place of: groove 2, when it holds oil, passes on
#: what the third land's gas carries into it (without it, straight onto the second land)
BYPASSED = {("ThirdLand", "mdot_up_groove2", "OilTransport", "mdot_from_groove2"): "SecondGroove"}


def connections(units) -> tuple:
    """:data:`CONNECTIONS` for a system of ``units``, less those a present unit replaces."""
    return tuple(c for c in CONNECTIONS if BYPASSED.get(c) not in units)


#: the oil that comes into each unit holding oil, by input (mdot_supply_streak is a part
#: of mdot_supply)
OIL_INPUTS = {"OilTransport": ("mdot_supply", "mdot_from_gap2", "mdot_from_groove2",
                               "mdot_from_groove1"),
              "ThirdLand": ("mdot_supply", "mdot_from_gap2", "mdot_from_groove2",
                            "mdot_from_groove3"),
              "SecondGroove": ("mdot_from_land2", "mdot_from_land3"),
              "FirstGroove": ("mdot_from_land1",),
              "CrownLand": ("mdot_up_scrape", "mdot_reverse_oil", "mdot_from_groove1"),
              "ThirdGroove": ("mdot_from_land3",)}


def unfed(units, links) -> dict:
    """The oil units of ``units`` that no unit among them feeds with oil (``links``:
    (source, output, unit, input)): {unit: the units that would}.  Such a unit holds
    nothing and passes nothing on, whatever the run."""
    out = {}
    for unit, inputs in OIL_INPUTS.items():
        if unit in units and not any(d == unit and i in inputs and s in units
                                     for s, _, d, i in links):
            out[unit] = sorted({s for s, _, d, i in CONNECTIONS if d == unit and i in inputs})
    return out


#: the unit outputs giving LOC per mechanism [kg/s]
LOC_SOURCES = {"up_scraping": "RingLinerLubrication.mdot_up_scrape1",
               "reverse_flow": "OilTransport.mdot_loc_gap1",
               "vaporization": "LinerVaporization.mdot_vap"}
#: per-cycle table: column -> (source key in the cycle means, scale to the column's unit)
CYCLE_COLUMNS = {
    "blowby [g/h]": ("GasNetwork.blowby", 3.6e6),
    "blowby_std [L/min]": ("GasNetwork.blowby_std", 6e4),
    **{f"P_fric{i} [W]": (f"RingLinerLubrication.P_fric{i}", 1.0) for i in (1, 2, 3)},
    **{f"LOC_{mech} [g/h]": (key, 3.6e6) for mech, key in LOC_SOURCES.items()},
    # the oil above the top ring by the path it takes (crown land): into the chamber
    # (thrown off, evaporated) or blown back down into groove 1
    "crown_throw_off [g/h]": ("CrownLand.mdot_throw_off", 3.6e6),
    "crown_vaporization [g/h]": ("CrownLand.mdot_vap_crown", 3.6e6),
    "crown_to_groove1 [g/h]": ("CrownLand.mdot_returned", 3.6e6),
    "oil_crown [mg]": ("CrownLand.m_oil_crown@end", 1e6),
    "oil_land2 [mg]": ("OilTransport.m_oil_land2@end", 1e6),
    "oil_released_land2 [g/h]": ("OilTransport.mdot_release", 3.6e6),
    # the path past the second ring (ThirdLand): up its gap onto the second land
    "oil_land3 [mg]": ("ThirdLand.m_oil_land3@end", 1e6),
    "up_gap2 [g/h]": ("ThirdLand.mdot_up_gap2", 3.6e6),
    "up_groove2 [g/h]": ("ThirdLand.mdot_up_groove2", 3.6e6),
    # groove 2's oil (SecondGroove): held, and out onto the second land and the third
    "oil_groove2 [mg]": ("SecondGroove.m_oil_groove2@end", 1e6),
    "groove2_to_land2 [g/h]": ("SecondGroove.mdot_to_land2", 3.6e6),
    "groove2_to_land3 [g/h]": ("SecondGroove.mdot_to_land3", 3.6e6),
    "oil_groove1 [mg]": ("FirstGroove.m_oil_groove1@end", 1e6),
    "groove1_to_crown [g/h]": ("FirstGroove.mdot_to_land1", 3.6e6),
    "groove1_to_land2 [g/h]": ("FirstGroove.mdot_to_land2", 3.6e6),
    "oil_groove3 [mg]": ("ThirdGroove.m_oil_groove3@end", 1e6),
    "groove3_to_land3 [g/h]": ("ThirdGroove.mdot_to_land3", 3.6e6),
    "groove3_to_crankcase [g/h]": ("ThirdGroove.mdot_to_crankcase", 3.6e6),
    "imep [bar]": ("EngineCycle.imep@end", 1e-5),
}
#: conserved quantities at the end of each cycle, reported as their drift from the first
#: cycle's value (round-off only): the units' oil accounts (held + released - supplied)
BALANCES = {"oil_balance_land2_drift [kg]": "OilTransport.m_balance@end",
             "oil_balance_liner_drift [kg]": "RingLinerLubrication.m_balance@end",
             "oil_balance_vapor_drift [kg]": "LinerVaporization.m_balance@end",
             "oil_balance_crown_drift [kg]": "CrownLand.m_balance@end",
             "oil_balance_land3_drift [kg]": "ThirdLand.m_balance@end",
             "oil_balance_groove1_drift [kg]": "FirstGroove.m_balance@end",
             "oil_balance_groove2_drift [kg]": "SecondGroove.m_balance@end",
             "oil_balance_groove3_drift [kg]": "ThirdGroove.m_balance@end"}
#: gas in the network minus what came from the cylinder and left as blow-by: constant
GAS_BALANCE = ("GasNetwork.m_network@end", "GasNetwork.m_from_cylinder@end", "GasNetwork.m_blowby@end")

#: what the master reports per cycle (master.results.cycle_table)
REPORT = {"loc": LOC_SOURCES, "columns": CYCLE_COLUMNS, "balances": BALANCES, "gas": GAS_BALANCE}
