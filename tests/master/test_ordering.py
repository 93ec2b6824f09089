"""Gauss-Seidel order from the connection graph."""
import random

from ringfmu.master.ordering import coupling_order, lagging_connections
from ringfmu.system.wiring import CONNECTIONS, DEFAULT_SYSTEM


def test_default_system_order_follows_the_signals():
    order = coupling_order(DEFAULT_SYSTEM, CONNECTIONS)
    assert order == list(DEFAULT_SYSTEM)
    lag = {(s, d) for s, _, d, _ in lagging_connections(order, CONNECTIONS)}
    assert lag == {("RingDynamics", "GasNetwork"), ("RingLinerLubrication", "RingDynamics")}


def test_any_listing_of_the_units_gives_an_order_with_the_fewest_lagging_signals():
    best = len(lagging_connections(list(DEFAULT_SYSTEM), CONNECTIONS))
    rng = random.Random(3)
    for _ in range(20):
        units = list(DEFAULT_SYSTEM)
        rng.shuffle(units)
        order = coupling_order(units, CONNECTIONS)
        assert order.index("CrankKinematics") < order.index("EngineCycle") < order.index("GasNetwork")
        assert len(lagging_connections(order, CONNECTIONS)) <= best


def test_a_chain_listed_backwards_is_stepped_forwards():
    conns = [("A", "y", "B", "u"), ("B", "y", "C", "u")]
    assert coupling_order(["C", "B", "A"], conns) == ["A", "B", "C"]
