"""Stepping strategies around the algorithm (the long-run settings of a scenario's
``[run]``):

* :class:`MultiRate`: *slow units* step every ``slow_step`` (a multiple of the step),
  with the mean of each coupled input over their step (mean mass flows carry the right
  amounts);
* :class:`PeriodicReplay`: when one cycle of what the fast units hand to the slow units
  repeats the previous one within ``periodic_tol`` (root-mean-square difference relative
  to each signal's largest magnitude), the fast units stop and that cycle is replayed to
  the slow units; every ``check_every`` cycles the fast units run one more cycle and
  replay goes on only if it still repeats (when the slow units feed any fast unit; if
  not, the stopped fast units take no input that could change and a check would only
  step on from where they stopped).  The switches are reported (``events``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class MultiRate:
    def __init__(self, execution, slow_units, h: float, slow_every: int, steps_per_cycle: int,
                 slow_step_deg: float, step_deg: float):
        if steps_per_cycle % slow_every:
            raise ValueError(f"slow_step = {slow_step_deg:g} deg must divide the cycle into "
                             f"whole steps of {step_deg:g} deg")
        self.ex, self.h, self.every = execution, h, slow_every
        self.slow = [u for u in execution.units if u.name in slow_units]
        self.fast = [u for u in execution.units if u.name not in slow_units]
        self.slow_names = {u.name for u in self.slow}
        # the signals the fast units hand to the slow ones (replayed)
        # (from fast units or from the driver: every coupled input not from a slow unit)
        self.handover = sorted({key for u in self.slow for key, _ in execution.inputs[u.name]
                                if key[0] not in self.slow_names})

    def after_fast_step(self, st):
        """Sum what the slow units are handed; on their step, step them on its means."""
        for key in self.handover:
            st.slow_sum[key] = st.slow_sum.get(key, 0.0) + st.latest[key]
        st.slow_n += 1
        if st.slow_n == self.every:
            if self.slow:
                means = {key: v / st.slow_n for key, v in st.slow_sum.items()}
                for u in self.slow:
                    previous = st.arrays[u.name]
                    self.ex.push(u, means, st.latest)
                    self.ex.step(u, self.h * self.every)
                    self.add_slow(st, u, previous)
            st.slow_sum, st.slow_n = {}, 0

    def add_slow(self, st, unit, previous):
        """A slow unit's outputs into the cycle sums for the fast steps of its last step:
        the ones before it held ``previous``, the last one the new outputs."""
        new = st.arrays[unit.name]
        part = new.copy() if self.every == 1 else previous * (self.every - 1) + new
        total = st.cycle_sum.get(unit.name)
        st.cycle_sum[unit.name] = part if total is None else total + part


@dataclass
class _ReplayPlan:
    inputs: list  # per slow step: slow unit -> its handover inputs (means)
    pushed: list  # per slow unit: (value references, keys taken from the latest values)
    fast_sums: dict  # fast unit -> sum of its outputs over the reference cycle
    end: dict  # fast unit -> its outputs at the cycle's end


class PeriodicReplay:
    def __init__(self, master, replay: bool, periodic_tol: float, check_every: int):
        self.m, self.tol, self.check_every = master, periodic_tol, check_every
        rates = master.rates
        # replay needs fast units to stop (a subsystem of slow units driven by a
        # recording has none: nothing to replay)
        self.on = bool(replay and rates.slow and rates.fast)
        # replay is checked only if the slow units feed the fast ones; else the stopped
        # fast units are a closed system and would just go on from where they stopped
        self.fed_back = any(s.name in rates.slow_names and d.name not in rates.slow_names
                            for s, _, d, _ in master.ex.links)
        self._plan_of = (None, None)  # (reference cycle, its _ReplayPlan)
        # what the fast units hand over (a driver's recorded cycle repeats by itself)
        fast = {u.name for u in rates.fast}
        self.compared = [key for key in rates.handover if key[0] in fast]

    def fast_step(self, st, k):
        """The fast units' step ``k`` of the cycle: replayed, or swept (and kept)."""
        m = self.m
        if st.replaying:
            m.ex.apply(st.reference[k])
        else:
            m.algorithm.sweep(st)
            if self.on:
                st.this_cycle.append({u.name: st.arrays[u.name] for u in m.rates.fast})

    def can_replay_cycle(self) -> bool:
        """A whole cycle can be replayed at once: replaying, at a cycle's start, nothing
        recorded or driven step by step."""
        m, st = self.m, self.m.state
        return (st.replaying and st.step % m.steps_per_cycle == 0 and not m.recorder.names
                and m.driver is None)

    def replay_cycle(self):
        """One replayed cycle with the slow units stepped on the reference cycle's means
        (taken once per reference: the fast units repeat it).  Gives what as many
        :meth:`Master.advance` calls give, to the bit, without a master step per fast step."""
        m = self.m
        st, plan, rates = m.state, self._plan(), m.rates
        S = rates.every
        st.cycle_sum = dict(plan.fast_sums)
        for values in plan.inputs:
            for u, (vrs, keys) in zip(rates.slow, plan.pushed):
                fed = values[u.name] + [st.latest[key] for key in keys]
                if fed:
                    u.fmu.setReal(vrs, fed)
                previous = st.arrays[u.name]
                m.ex.step(u, m.h * S)
                rates.add_slow(st, u, previous)
        m.ex.apply(plan.end)
        st.cycle_steps = m.steps_per_cycle
        st.step += m.steps_per_cycle
        m.end_of_cycle()

    def _plan(self):
        """What a replayed cycle feeds the slow units, per slow step (the means of the
        handover signals, summed in the order of :meth:`Master.advance`), and the fast
        units' cycle sums and last outputs."""
        m = self.m
        st, rates, ex = m.state, m.rates, m.ex
        if self._plan_of[0] is not st.reference:
            S = rates.every
            handover = set(rates.handover)
            inputs = []
            for j in range(0, m.steps_per_cycle, S):
                totals = {}
                for snap in st.reference[j:j + S]:
                    for key in rates.handover:
                        totals[key] = totals.get(key, 0.0) + float(snap[key[0]][ex.index[key]])
                inputs.append({u.name: [totals[key] / S for key, _ in ex.inputs[u.name]
                                        if key in handover] for u in rates.slow})
            pushed = [([vr for key, vr in ex.inputs[u.name] if key in handover]
                       + [vr for key, vr in ex.inputs[u.name] if key not in handover],
                       [key for key, _ in ex.inputs[u.name] if key not in handover])
                      for u in rates.slow]
            fast_sums = {}
            for snap in st.reference:
                for name, values in snap.items():
                    total = fast_sums.get(name)
                    fast_sums[name] = values.copy() if total is None else total + values
            self._plan_of = (st.reference, _ReplayPlan(inputs, pushed, fast_sums, st.reference[-1]))
        return self._plan_of[1]

    def end_of_cycle(self, st):
        """Switch between stepping and replaying at a cycle's end."""
        if not self.on:
            st.this_cycle = []
            return
        if st.replaying:
            st.since_check += 1
            if self.fed_back and st.since_check >= self.check_every:  # step the fast units a cycle
                st.replaying, st.since_check = False, 0
                st.previous, st.this_cycle = st.reference, []
                st.events.append((st.cycle, "check: fast units stepped for one cycle"))
            return
        if st.previous is not None:
            diff = cycle_difference(st.previous, st.this_cycle, self.compared, self.m.ex.index)
            if diff <= self.tol:
                st.replaying, st.reference, st.since_check = True, st.this_cycle, 0
                st.events.append((st.cycle, f"replay: fast units periodic (difference {diff:.2e} "
                                            f"<= {self.tol:g})" + (
                                                "" if self.fed_back else
                                                "; no checks: the slow units feed no fast unit")))
            elif st.events and st.events[-1][1].startswith("check"):
                st.events.append((st.cycle, f"stepping: fast units changed by {diff:.2e}"))
        st.previous, st.this_cycle = st.this_cycle, []


def cycle_difference(a, b, keys, index):
    """Largest root-mean-square difference between two cycles of handover signals, relative
    to each signal's largest magnitude (an event one step earlier, e.g. a ring lifting,
    counts by its duration, not by its jump)."""
    worst = 0.0
    for key in keys:
        x = np.array([s[key[0]][index[key]] for s in a])
        y = np.array([s[key[0]][index[key]] for s in b])
        scale = max(np.abs(x).max(), np.abs(y).max(), 1e-300)
        worst = max(worst, float(np.sqrt(np.mean((x - y) ** 2)) / scale))
    return worst


#: changes of a LOC below this count as none [kg/s]: 1 ug/h, under the tolerance's share
#: (1e-3) of any LOC from 1 mg/h up (seed 000's least is 0.085 g/h), so it only lets a
#: LOC that is all but nil end the run
LOC_FLOOR = 1e-6 / 3.6e6
#: rounds of settles at most, while the oil the settling units pass each other changes
ROUNDS = 4


def settle_stages(names, links) -> list[list[str]]:
    """The settling units in the order they settle, one stage per cycle: a unit after
    every settling unit that feeds it (through the scenario's connections).  Units that
    feed each other (the second land's oil down the second ring gap onto the third land,
    the third land's up it) settle one after the other in ``names``' order, and then once
    more each, on the others' settled outputs (a second Gauss-Seidel pass over the loop);
    a stage holds no unit twice, and a unit never settles in two stages running."""
    names = list(names)
    feeds = {n: {s.name for s, _, d, _ in links if d.name == n and s.name in names} - {n}
             for n in names}
    reach = {n: _reachable(n, feeds) for n in names}  # the units n is fed by, directly or not
    # strongly connected groups (units that feed each other), in names' order
    groups: list[list[str]] = []
    for n in names:
        if not any(n in g for g in groups):
            groups.append([m for m in names if m == n or (m in reach[n] and n in reach[m])])
    depth: dict = {}

    def of(i):  # longest chain of groups feeding group i (the groups form no loop)
        if i not in depth:
            before = [j for j, g in enumerate(groups) if j != i and any(m in reach[n] for n in
                                                                         groups[i] for m in g)]
            depth[i] = max((of(j) + _passes(groups[j]) for j in before), default=0)
        return depth[i]

    stages: dict = {}
    for i, g in enumerate(groups):
        for k, n in enumerate(g * (2 if len(g) > 1 else 1)):
            stages.setdefault(of(i) + k, []).append(n)
    return [stages[k] for k in sorted(stages)]


def _passes(group) -> int:
    """Stages a group takes: one per unit, twice over for a loop."""
    return len(group) * (2 if len(group) > 1 else 1)


def _reachable(n, feeds) -> set:
    seen, todo = set(), list(feeds[n])
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(feeds[m])
    return seen


class Equilibrium:
    """``simulate --equilibrium``: the periodic state of the slow units without replaying
    the thousands of cycles their oil takes to settle.

    Once the fast units repeat (replay is on) and the slow units have stepped one whole
    replayed cycle (or, for units driven by a recorded cycle alone, after their first
    cycle), every unit that declares a Boolean input ``settle`` sees it rise at the
    next cycle's start: the unit solves for its own periodic state under the inputs of its
    last cycle (its modelDescription says so; the master knows nothing else of it).  A
    unit fed by another settling unit (the crown land by the second land's reverse-flow
    oil) settles one cycle after it, on a cycle of its settled outputs: settled together,
    it took the inputs from before and held its heavy species' slow filling.  Units that
    feed each other (the second and third lands through the second ring gap) settle in
    turn, twice over (:func:`settle_stages`); where the oil they hand each other (the
    cycle means of the outputs linking two settling units) does not repeat within ``tol``
    of itself the cycle after, or where it differs by more from what the unit it goes to
    saw at its last settle (that unit is then periodic under other inputs than it gets,
    and fills or drains over thousands of cycles unseen), they all settle once more on it, up to
    ``ROUNDS`` rounds (land 3 filled by 1.5 % a cycle after the second land, the third and
    groove 2 had settled twice each at the throttled seed 004 load).  The run then stops at the end
    of the first cycle after the last settle at which that oil repeats and the watched
    per-cycle means (the LOC by mechanism) repeat the cycle before within ``tol`` of their
    total, or by under ``LOC_FLOOR``: a LOC that is all but nil (1e-9 g/h beside a 10 g/h supply) can
    creep by more than ``tol`` of itself for hundreds of cycles while the land's balance
    is closed to 1e-7, and no measurement tells such changes apart.
    """

    def __init__(self, master, on: bool, tol: float, watched):
        names = {u.name for u in master.units}
        self.on, self.tol = on, tol
        self.watched = [key for key in (tuple(k.split(".", 1)) for k in watched) if key[0] in names]
        self.units = [u for u in master.units
                      if getattr(u.variables.get("settle"), "causality", None) == "input"
                      and u.variables["settle"].type == "Boolean"]
        self.order = settle_stages([u.name for u in self.units], master.ex.links)
        self.stages = len(self.order)
        # what the settling units hand each other (the lands' and grooves' oil), by the
        # unit it goes to: settled one after the other, the last one's change reaches the
        # others only by stepping; ``seen``: the cycle means of it each unit's last settle saw
        settling = {u.name for u in self.units}
        self.into = {n: sorted({(s.name, o) for s, o, d, _ in master.ex.links
                                if d.name == n and s.name in settling and s is not d})
                     for n in settling}
        self.handed = sorted({key for keys in self.into.values() for key in keys})
        self.seen: dict = {}
        self.rounds = 1
        # units driven by a recorded cycle, none feeding another (a sweep's oil transport):
        # their inputs repeat from the first cycle on, so they can settle after it
        self.driven = master.driver is not None and not master.ex.links
        if on and not self.units:
            raise ValueError("--equilibrium: no unit of the scenario declares a Boolean input "
                             "settle (OilTransport does)")
        if on and not (master.replay.on or self.driven):
            raise ValueError("--equilibrium needs replay = true in [run] and slow units: the "
                             "slow units settle on a replayed cycle of the fast units")
        for u in self.units if on else ():  # their own stop (in initialization mode)
            if "settle_tol" in u.variables:
                u.fmu.setReal([u.variables["settle_tol"].valueReference], [tol])

    def end_of_cycle(self, st):
        if not self.on:
            return
        ready = (st.replaying and st.since_check >= 1) or (self.driven and st.cycle >= 1)
        if st.settle_cycle is None and ready:
            st.settle_cycle = st.cycle
        if st.settle_cycle is None:
            return
        if self.handed and st.cycle == st.settle_cycle + self.stages + 1:
            stale = self._stale(st)
            if self.rounds < ROUNDS and (stale or not self._repeats(st, self.handed, self.tol)):
                # the oil they pass on still moves, or is not what a unit settled on: all
                # of them settle once more, on it
                self.rounds += 1
                st.settle_cycle = st.cycle
                st.events.append((st.cycle, f"equilibrium: the oil the settled units pass on "
                                            f"still changes; round {self.rounds} of their settles"))
            elif stale:
                st.events.append((st.cycle, f"equilibrium: after {ROUNDS} rounds of settles, "
                                            f"not periodic by {stale}"))
        stage = st.cycle - st.settle_cycle  # this cycle's settle stage, the last one's off
        self._set(stage - 1, False)
        if stage < self.stages:
            names = self._set(stage, True)
            # a unit settles on the cycle just ended: the oil handed to it then
            self.seen.update({n: {k: st.rows[-1].get(k, 0.0) for k in self.into[n]} for n in names})
            st.events.append((st.cycle, f"equilibrium: {', '.join(names)} "
                                        f"settle{'s' if len(names) == 1 else ''} on the "
                                        + ("replayed cycle" if stage == 0 and self.rounds == 1
                                           else "cycle of the settled units before them")))

    def _set(self, stage: int, value: bool) -> list[str]:
        names = self.order[stage] if 0 <= stage < self.stages else []
        for u in self.units:
            if u.name in names:
                u.fmu.setBoolean([u.variables["settle"].valueReference], [value])
        return names

    def reached(self, st) -> bool:
        """Two whole cycles after the last settle whose watched means agree within tol."""
        if (not self.on or st.settle_cycle is None
                or st.cycle < st.settle_cycle + self.stages + 1):
            return False
        a, b = st.rows[-2], st.rows[-1]
        total = sum(abs(b.get(k, 0.0)) for k in self.watched)
        return (all(abs(b.get(k, 0.0) - a.get(k, 0.0)) <= self.tol * total + LOC_FLOOR
                    for k in self.watched) and self._repeats(st, self.handed, self.tol)
                and (self.rounds >= ROUNDS or not self._stale(st)))

    def _stale(self, st) -> str:
        """Where the oil handed to a unit differs from what its last settle saw by more
        than tol of itself (or LOC_FLOOR): its settled state is then not periodic under
        what it gets.  The worst such input, '' for none."""
        now, worst = st.rows[-1], (0.0, "")
        for n, seen in self.seen.items():
            for k, was in seen.items():
                off = abs(now.get(k, 0.0) - was) - LOC_FLOOR
                if off > self.tol * abs(now.get(k, 0.0)) and off / max(abs(was), 1e-300) > worst[0]:
                    worst = (off / max(abs(was), 1e-300), f"{n}'s {'.'.join(k)} {was:.4g} -> "
                                                          f"{now.get(k, 0.0):.4g} since its settle")
        return worst[1]

    @staticmethod
    def _repeats(st, keys, tol) -> bool:
        """The cycle means of ``keys`` repeat the cycle before within tol of themselves
        (or by under LOC_FLOOR)."""
        a, b = st.rows[-2], st.rows[-1]
        return all(abs(b.get(k, 0.0) - a.get(k, 0.0)) <= tol * abs(b.get(k, 0.0)) + LOC_FLOOR
                   for k in keys)
