"""Gauss-Seidel order of the units from their connection graph.

In a Gauss-Seidel step a unit sees what the units before it computed in this step and
the previous step's values of those after it.  The order chosen is the one with the
fewest such lagging connections (a minimum feedback arc set: exact by enumeration up to
eight units, greedy beyond); ties keep the order given.  In the ring pack the loops
gas network <-> ring dynamics <-> lubrication leave the ring lifts/twists and the ring
friction one step behind.
"""
from __future__ import annotations

import itertools

EXACT_UP_TO = 8


def lagging_connections(order, connections) -> list[tuple]:
    """The connections that take a value from the previous step (feedback) in this order."""
    pos = {u: i for i, u in enumerate(order)}
    return [c for c in connections if c[0] in pos and c[2] in pos and pos[c[0]] >= pos[c[2]]]


def coupling_order(units, connections) -> list[str]:
    """Units in stepping order; connections are (source, output, target, input)."""
    units = list(units)
    conns = [c for c in connections if c[0] in units and c[2] in units and c[0] != c[2]]
    if len(units) <= EXACT_UP_TO:
        return list(min(itertools.permutations(units),
                        key=lambda order: (len(lagging_connections(order, conns)),
                                           [units.index(u) for u in order])))
    placed: list[str] = []
    while len(placed) < len(units):  # greedy: fewest connections from units not yet placed
        rest = [u for u in units if u not in placed]
        lag = {u: sum(1 for s, _, d, _ in conns if d == u and s not in placed) for u in rest}
        placed.append(min(rest, key=lambda u: (lag[u], units.index(u))))
    return placed
