"""What the oil units around the rings hand each other (the crown, second and third
lands, the grooves): each one's supply is what its sources sent, but for what is on its
way."""
import numpy as np

from ringfmu.system.wiring import OIL_INPUTS


def check(sc, res) -> dict:
    """Each such unit's ``m_supplied`` at the end of the run against the cycle means of
    its sources' rates over the run (the replayed fast units' own running totals stop
    with their reference cycle): a source against the coupling order reaches it one slow
    step late (Gauss-Seidel), so at most one slow step of each source's largest flow is
    on its way.  Returns {unit: oil it was handed [kg]}."""
    period, slow_step = 4.0 * np.pi / sc.speed, np.radians(sc.slow_step_deg) / sc.speed  # [s]
    cols, last = res["columns"], res["cycles"][-1]
    handed = {}
    for unit, inputs in OIL_INPUTS.items():
        if unit not in sc.units:
            continue
        sources = [f"{s}.{o}" for s, o, d, i in sc.connections
                   if d == unit and i in inputs and s in sc.units]
        sent = sum(r[k] for r in res["cycles"] for k in sources) * period
        in_flight = sum(np.abs(cols[k]).max() for k in sources) * slow_step
        got = last[f"{unit}.m_supplied@end"]
        assert abs(got - sent) <= in_flight * (1 + 1e-9) + 1e-9 * sent + 1e-18, (unit, got, sent)
        handed[unit] = sent
    return handed
