"""Fixed-step Gauss-Seidel co-simulation of the units through FMI (fmpy low-level API).

The master reaches the units only through FMI calls, so whatever it does a third-party
co-simulation tool could do as well.  The communication step is a fixed crank angle.

Multi-rate and periodic replay (the long-run settings of a scenario's ``[run]``):

* *slow units* (``slow_units``, default the oil transport and the vaporization) step
  every ``slow_step`` (a multiple of the step), with the mean of each coupled input over
  their step (mean mass flows carry the right amounts);
* ``replay = true``: when one cycle of what the fast units hand to the slow units
  repeats the previous one within ``periodic_tol`` (root-mean-square difference relative
  to each signal's largest magnitude),
  the fast units stop and that cycle is replayed to the slow units; every
  ``check_every`` cycles the fast units run one more cycle and replay goes on only if it
  still repeats (when the slow units feed any fast unit; if not, the stopped fast units
  take no input that could change and a check would only step on from where they
  stopped).  The switches are reported (``events``).

``iterations`` > 1: per step, the feedback loop (the units between the first one fed back
and the last one feeding back) is repeated from saved FMU states until the fed-back
signals agree to ``iteration_tol``; else those signals lag one step.

A run can be saved (every unit's serialized FMU state plus the master's own state) and
resumed; the resumed run equals the uninterrupted one.
"""
from __future__ import annotations

import pickle
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from tqdm import tqdm

from .scenario import Scenario
from .unpacked import unpacked


@dataclass
class Unit:
    """One instantiated FMU and the value references the master uses."""

    name: str
    fmu: FMU2Slave
    variables: dict  # name -> fmpy ScalarVariable
    outputs: list  # output names, in value-reference order
    out_vrs: list
    time: float = 0.0  # the unit's own communication time (frozen during replay)
    pooled: bool = False  # the instance belongs to a pool and outlives the run

    @property
    def keys(self):
        return [(self.name, o) for o in self.outputs]


@dataclass
class Recording:
    """Some units' outputs step by step (what those units handed on after each step);
    drives a subsystem in their place (``Master(driver=...)``): step k of a run gets
    ``steps[k % len(steps)]``, so one cycle repeats (the periodic state of the units
    left out) and a recording from the start of a run replays that run."""

    keys: dict  # unit -> its output names, in the order of the arrays
    steps: list  # per step: unit -> array of its outputs
    step_deg: float
    #: unit -> outputs at initialization; None: the end of the cycle (periodic); a unit
    #: missing from it is not set at initialization (its inputs keep their start values)
    start: dict | None = None

    def at_start(self) -> dict:
        return self.steps[-1] if self.start is None else self.start

    def lagged(self, unit, name) -> "Recording":
        """``unit``'s outputs as a unit before it in the coupling order read them (a
        fed-back signal): one step late, the outputs at initialization first, nothing at
        initialization; renamed ``name``.  Needs a recording from the start of a run."""
        if self.start is None:
            raise ValueError("a lagged recording needs the outputs at initialization (record_whole)")
        steps = [self.start, *self.steps[:-1]]
        return Recording({name: self.keys[unit]}, [{name: s[unit]} for s in steps], self.step_deg, {})


def averaged(rec: Recording, every: int) -> Recording:
    """The recording at a step ``every`` times longer, each step the mean of the ones it
    spans, summed in order as the master sums a slow unit's inputs (so a slow unit driven
    by it at its own step gets the same inputs; the start is kept)."""
    if len(rec.steps) % every:
        raise ValueError(f"{len(rec.steps)} steps do not make whole steps of {every}")
    steps = []
    for k in range(0, len(rec.steps), every):
        mean = {}
        for unit in rec.keys:
            total = 0.0
            for s in rec.steps[k:k + every]:
                total = total + s[unit]
            mean[unit] = total / every
        steps.append(mean)
    return Recording(rec.keys, steps, rec.step_deg * every, rec.at_start())


def merged(*recordings: Recording) -> Recording:
    """One recording of the units of several taken at the same step; a shorter one (a
    periodic cycle) repeats over the longest, whose length it must divide."""
    n = max(len(r.steps) for r in recordings)
    if any(n % len(r.steps) for r in recordings):
        raise ValueError(f"recordings of {[len(r.steps) for r in recordings]} steps do not tile")
    keys, start = {}, {}
    for r in recordings:
        keys.update(r.keys)
        start.update(r.at_start())
    steps = [{u: v for r in recordings for u, v in r.steps[k % len(r.steps)].items()}
             for k in range(n)]
    return Recording(keys, steps, recordings[0].step_deg, start)


@dataclass
class MasterState:
    """Everything the master keeps between steps (saved with the FMU states)."""

    step: int = 0  # fast steps done
    cycle: int = 0  # completed cycles
    replaying: bool = False
    latest: dict = field(default_factory=dict)  # (unit, output) -> value
    arrays: dict = field(default_factory=dict)  # unit -> its Real outputs (out_vrs order)
    slow_sum: dict = field(default_factory=dict)  # (unit, output) -> sum over the slow step
    slow_n: int = 0
    cycle_sum: dict = field(default_factory=dict)  # unit -> sum of its outputs over the cycle
    cycle_steps: int = 0
    this_cycle: list = field(default_factory=list)  # per step: fast unit -> outputs (replay only)
    previous: list | None = None  # the cycle before (for the periodicity test)
    reference: list | None = None  # the cycle being replayed
    since_check: int = 0
    rows: list = field(default_factory=list)  # per-cycle means of every output
    events: list = field(default_factory=list)
    traces: list = field(default_factory=list)  # (time, snapshot) of traced steps
    iterations_used: int = 1  # most fixed-point iterations one step needed
    residual: float = 0.0  # largest change of a fed-back signal in a step that hit the limit
    unconverged_steps: int = 0
    feedback_scale: object = 0.0  # largest magnitude of each fed-back signal so far
    recorded: list = field(default_factory=list)  # this cycle (or run) of the recorded units
    record_start: dict | None = None  # the recorded units' outputs at initialization
    cycle_seconds: list = field(default_factory=list)  # wall time of each cycle [s]
    clock: float | None = None
    last_recorded: list | None = None  # the last complete one


def _set(fmu: FMU2Slave, var, value):
    setter = {"Real": fmu.setReal, "Integer": fmu.setInteger, "Boolean": fmu.setBoolean,
              "String": fmu.setString}[var.type]
    setter([var.valueReference], [value])


def _open(name, path, start_values) -> Unit:
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unpacked(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(loggingOn=False, callbacks=None)
    fmu.setupExperiment(startTime=0.0)
    return prepare(name, md, fmu, start_values)


def prepare(name, md, fmu: FMU2Slave, start_values) -> Unit:
    """An instantiated FMU after setupExperiment: start values set, left in
    initialization mode (run() sets the coupled inputs first)."""
    variables = {v.name: v for v in md.modelVariables}
    for key, value in start_values.items():
        _set(fmu, variables[key], value)
    fmu.enterInitializationMode()
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    return Unit(name, fmu, variables, [v.name for v in outs], [v.valueReference for v in outs])


def fmu_paths(fmu_dir, units, given=None) -> dict:
    """Unit -> its FMU: ``given[unit]``, else ``fmu_dir/<unit>.fmu`` (building them is the
    caller's job: ringfmu build)."""
    given = given or {}
    paths = {u: Path(given[u]) if u in given else Path(fmu_dir) / f"{u}.fmu" for u in units}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"no FMU {', '.join(missing)}; build the units first (ringfmu build)")
    return paths


class Master:
    """The units of a scenario, their coupling and the stepping rules."""

    def __init__(self, scenario: Scenario, fmu_dir="fmus", opener=None, driver: Recording | None = None,
                 record=(), paths=None, record_whole=False):
        """``driver``: a recording of units that are not stepped; their outputs are
        replayed to the scenario's units step by step (a subsystem run in the periodic
        state of the rest, or in a recorded run of them).  ``record``: units whose last
        complete cycle is kept, or with ``record_whole`` every step from initialization."""
        self.sc = scenario
        self.driver = driver
        self.record = tuple(record)
        self.record_whole = record_whole
        if driver is not None and abs(driver.step_deg - scenario.step_deg) > 1e-12:
            raise ValueError(f"driver recorded at {driver.step_deg:g} deg cannot drive a run at "
                             f"{scenario.step_deg:g} deg")
        paths = paths or fmu_paths(fmu_dir, scenario.units, scenario.fmu_files)
        self.units: list[Unit] = []
        opener = opener or _open  # a test may put an in-process reference behind the same calls
        for name in scenario.units:
            self.units.append(opener(name, str(paths[name]), scenario.start_values[name]))
        by_name = {u.name: u for u in self.units}
        self.links = [(by_name[s], so, by_name[d], by_name[d].variables[di].valueReference)
                      for s, so, d, di in scenario.connections if s in by_name and d in by_name]
        # per unit: the (source, output) keys and value references of its coupled inputs
        self.inputs = {u.name: [((s.name, o), vr) for s, o, d, vr in self.links if d is u]
                       for u in self.units}
        self.keys = {u.name: u.keys for u in self.units}
        if driver is not None:
            for s, so, d, di in scenario.connections:
                if s in driver.keys and s not in by_name and d in by_name:
                    self.inputs[d].append(((s, so), by_name[d].variables[di].valueReference))
            self.keys.update({name: [(name, o) for o in outs] for name, outs in driver.keys.items()})
        self.index = {k: i for keys in self.keys.values() for i, k in enumerate(keys)}
        self.h = np.radians(scenario.step_deg) / scenario.speed
        self.steps_per_cycle = int(round(720.0 / scenario.step_deg))
        self.slow_every = max(1, int(round(scenario.slow_step_deg / scenario.step_deg)))
        if self.steps_per_cycle % self.slow_every:
            raise ValueError(f"slow_step = {scenario.slow_step_deg:g} deg must divide the cycle into "
                             f"whole steps of {scenario.step_deg:g} deg")
        self.slow = [u for u in self.units if u.name in scenario.slow_units]
        self.fast = [u for u in self.units if u.name not in scenario.slow_units]
        # fixed-point iteration: the fast units from the first one fed back to the last
        # one feeding back (gas network .. lubrication in the ring pack)
        pos = {u.name: i for i, u in enumerate(self.fast)}
        lag = [(s.name, o, d.name) for s, o, d, _ in self.links
               if s.name in pos and d.name in pos and pos[s.name] >= pos[d.name]]
        self.feedback = sorted({(s, o) for s, o, _ in lag})
        self.loop = (self.fast[min(pos[d] for _, _, d in lag):max(pos[s] for s, _, _ in lag) + 1]
                     if lag else [])
        # the signals the fast units hand to the slow ones (replayed)
        # (from fast units or from the driver: every coupled input not from a slow unit)
        slow_names = self.slow_names = {u.name for u in self.slow}
        self.handover = sorted({key for u in self.slow for key, _ in self.inputs[u.name]
                                if key[0] not in slow_names})
        # replay needs fast units to stop (a subsystem of slow units driven by a
        # recording has none: nothing to replay)
        self.replays = bool(scenario.replay and self.slow and self.fast)
        # replay is checked only if the slow units feed the fast ones; else the stopped
        # fast units are a closed system and would just go on from where they stopped
        self.fed_back = any(s.name in slow_names and d.name not in slow_names
                            for s, _, d, _ in self.links)
        self.state = MasterState()
        self._replay_plan = (None, None)  # (reference cycle, its _ReplayPlan)

    # --- FMI plumbing -------------------------------------------------------------
    def _read(self, unit):
        values = unit.fmu.getReal(unit.out_vrs)
        self.state.arrays[unit.name] = np.asarray(values, dtype=float)
        self.state.latest.update(zip(self.keys[unit.name], values))

    def _push(self, unit, values, fallback=None):
        # one setReal per unit; a unit later in the order has no value yet at
        # initialization: the input keeps its start value until then
        if fallback is None:
            pairs = [(vr, values[key]) for key, vr in self.inputs[unit.name] if key in values]
        else:  # values first, else the fallback's
            pairs = [(vr, values[key] if key in values else fallback[key])
                     for key, vr in self.inputs[unit.name] if key in values or key in fallback]
        if pairs:
            unit.fmu.setReal([vr for vr, _ in pairs], [v for _, v in pairs])

    def _apply(self, snapshot):
        """Outputs of units not stepped now (replayed or driven): unit -> array."""
        for name, values in snapshot.items():
            self.state.arrays[name] = values
            self.state.latest.update(zip(self.keys[name], values))

    def initialize(self):
        if self.driver is not None:
            self._apply(self.driver.at_start())
        for u in self.units:  # in coupling order: inputs from the units before
            self._push(u, self.state.latest)
            u.fmu.exitInitializationMode()
            self._read(u)
        if self.record:
            self.state.record_start = {name: self.state.arrays[name].copy() for name in self.record}

    def _step(self, unit, h):
        unit.fmu.doStep(currentCommunicationPoint=unit.time, communicationStepSize=h)
        unit.time += h
        self._read(unit)

    # --- one replayed cycle, at the slow step --------------------------------------------
    def can_replay_cycle(self) -> bool:
        """A whole cycle can be replayed at once: replaying, at a cycle's start, nothing
        recorded or driven step by step."""
        st = self.state
        return (st.replaying and st.step % self.steps_per_cycle == 0 and not self.record
                and self.driver is None)

    def replay_cycle(self):
        """One replayed cycle with the slow units stepped on the reference cycle's means
        (taken once per reference: the fast units repeat it).  Gives what as many
        :meth:`advance` calls give, to the bit, without a master step per fast step."""
        st, plan = self.state, self._plan()
        S = self.slow_every
        st.cycle_sum = dict(plan.fast_sums)
        for values in plan.inputs:
            for u, (vrs, keys) in zip(self.slow, plan.pushed):
                fed = values[u.name] + [st.latest[key] for key in keys]
                if fed:
                    u.fmu.setReal(vrs, fed)
                previous = st.arrays[u.name]
                self._step(u, self.h * S)
                self._add_slow(u, previous)
        self._apply(plan.end)
        st.cycle_steps = self.steps_per_cycle
        st.step += self.steps_per_cycle
        self._end_of_cycle()

    def _plan(self):
        """What a replayed cycle feeds the slow units, per slow step (the means of the
        handover signals, summed in the order of :meth:`advance`), and the fast units'
        cycle sums and last outputs."""
        st = self.state
        if self._replay_plan[0] is not st.reference:
            S = self.slow_every
            handover = set(self.handover)
            inputs = []
            for j in range(0, self.steps_per_cycle, S):
                totals = {}
                for snap in st.reference[j:j + S]:
                    for key in self.handover:
                        totals[key] = totals.get(key, 0.0) + float(snap[key[0]][self.index[key]])
                inputs.append({u.name: [totals[key] / S for key, _ in self.inputs[u.name]
                                        if key in handover] for u in self.slow})
            pushed = [([vr for key, vr in self.inputs[u.name] if key in handover]
                       + [vr for key, vr in self.inputs[u.name] if key not in handover],
                       [key for key, _ in self.inputs[u.name] if key not in handover])
                      for u in self.slow]
            fast_sums = {}
            for snap in st.reference:
                for name, values in snap.items():
                    total = fast_sums.get(name)
                    fast_sums[name] = values.copy() if total is None else total + values
            plan = _ReplayPlan(inputs, pushed, fast_sums, st.reference[-1])
            self._replay_plan = (st.reference, plan)
        return self._replay_plan[1]

    # --- one fast step ----------------------------------------------------------------
    def advance(self):
        st = self.state
        k = st.step % self.steps_per_cycle
        if self.driver is not None:
            self._apply(self.driver.steps[st.step % len(self.driver.steps)])
        if st.replaying:
            self._apply(st.reference[k])
        else:
            self._fast_sweep()
            if self.replays:
                st.this_cycle.append({u.name: st.arrays[u.name] for u in self.fast})
        for key in self.handover:
            st.slow_sum[key] = st.slow_sum.get(key, 0.0) + st.latest[key]
        st.slow_n += 1
        if st.slow_n == self.slow_every:
            if self.slow:
                means = {key: v / st.slow_n for key, v in st.slow_sum.items()}
                for u in self.slow:
                    previous = st.arrays[u.name]
                    self._push(u, means, st.latest)
                    self._step(u, self.h * self.slow_every)
                    self._add_slow(u, previous)
            st.slow_sum, st.slow_n = {}, 0
        for name, values in st.arrays.items():
            if name in self.slow_names:  # summed at their own step
                continue
            total = st.cycle_sum.get(name)
            st.cycle_sum[name] = values.copy() if total is None else total + values
        if self.record:
            st.recorded.append({name: st.arrays[name].copy() for name in self.record})
        st.cycle_steps += 1
        st.step += 1
        if st.step % self.steps_per_cycle == 0:
            self._end_of_cycle()

    def _add_slow(self, unit, previous):
        """A slow unit's outputs into the cycle sums for the fast steps of its last step:
        the ones before it held ``previous``, the last one the new outputs."""
        st = self.state
        new = st.arrays[unit.name]
        part = new.copy() if self.slow_every == 1 else previous * (self.slow_every - 1) + new
        total = st.cycle_sum.get(unit.name)
        st.cycle_sum[unit.name] = part if total is None else total + part

    def _fast_sweep(self):
        """Gauss-Seidel over the fast units; with ``iterations`` > 1 the feedback loop is
        repeated from saved FMU states until its fed-back signals change by less than
        ``iteration_tol`` (relative)."""
        st, sc = self.state, self.sc
        loop = self.loop if sc.iterations > 1 else []
        for u in self.fast:
            if u is (loop[0] if loop else None):
                break
            self._push(u, st.latest)
            self._step(u, self.h)
        if not loop:
            return
        saved = [(u.fmu.getFMUstate(), u.time) for u in loop]
        previous, change = None, float("inf")
        for it in range(sc.iterations):
            if it:
                for u, (s, t) in zip(loop, saved):
                    u.fmu.setFMUstate(s)
                    u.time = t
            for u in loop:
                self._push(u, st.latest)
                self._step(u, self.h)
            values = np.array([st.latest[k] for k in self.feedback])
            st.feedback_scale = np.maximum(st.feedback_scale, np.abs(values))
            if previous is not None:  # change relative to each signal's largest value so far
                change = float(np.max(np.abs(values - previous) / np.maximum(st.feedback_scale, 1e-300)))
                if change <= sc.iteration_tol:
                    break
            previous = values
        else:  # the limit was reached
            st.residual = max(st.residual, change)
            st.unconverged_steps += 1
        st.iterations_used = max(st.iterations_used, it + 1)
        for u, (s, _) in zip(loop, saved):
            u.fmu.freeFMUstate(s)
        for u in self.fast[self.fast.index(loop[-1]) + 1:]:
            self._push(u, st.latest)
            self._step(u, self.h)

    def _end_of_cycle(self):
        st, sc = self.state, self.sc
        row = {key: v / st.cycle_steps for name, total in st.cycle_sum.items()
               for key, v in zip(self.keys[name], total)}
        row.update({(u, f"{o}@end"): v for (u, o), v in st.latest.items()})
        st.rows.append(row)
        st.cycle_sum, st.cycle_steps = {}, 0
        st.cycle += 1
        now = time.perf_counter()
        st.cycle_seconds.append(now - (st.clock or now))
        st.clock = now
        if self.record and not self.record_whole:
            st.last_recorded, st.recorded = st.recorded, []
        if not self.replays:
            st.this_cycle = []
            return
        if st.replaying:
            st.since_check += 1
            if self.fed_back and st.since_check >= sc.check_every:  # run the fast units one more cycle
                st.replaying, st.since_check = False, 0
                st.previous, st.this_cycle = st.reference, []
                st.events.append((st.cycle, "check: fast units stepped for one cycle"))
            return
        if st.previous is not None:
            diff = _cycle_difference(st.previous, st.this_cycle, self.handover, self.index)
            if diff <= sc.periodic_tol:
                st.replaying, st.reference, st.since_check = True, st.this_cycle, 0
                st.events.append((st.cycle, f"replay: fast units periodic (difference {diff:.2e} "
                                            f"<= {sc.periodic_tol:g})" + (
                                                "" if self.fed_back else
                                                "; no checks: the slow units feed no fast unit")))
            elif st.events and st.events[-1][1].startswith("check"):
                st.events.append((st.cycle, f"stepping: fast units changed by {diff:.2e}"))
        st.previous, st.this_cycle = st.this_cycle, []

    # --- save and resume ---------------------------------------------------------------
    def save(self, path):
        fmus = {}
        for u in self.units:
            s = u.fmu.getFMUstate()
            fmus[u.name] = (bytes(u.fmu.serializeFMUstate(s)), u.time)
            u.fmu.freeFMUstate(s)
        with Path(path).open("wb") as f:
            pickle.dump({"scenario": self.sc.path.name, "units": fmus, "master": self.state}, f)

    def restore(self, path):
        with Path(path).open("rb") as f:
            data = pickle.load(f)
        for u in self.units:
            blob, u.time = data["units"][u.name]
            s = u.fmu.deSerializeFMUstate(blob)
            u.fmu.setFMUstate(s)
            u.fmu.freeFMUstate(s)
        self.state = data["master"]

    def recording(self) -> Recording | None:
        """The last complete cycle of the ``record`` units, or with ``record_whole`` the
        run from initialization."""
        st = self.state
        keys = {n: [o for _, o in self.keys[n]] for n in self.record}
        if self.record and self.record_whole:
            return Recording(keys, list(st.recorded), self.sc.step_deg, st.record_start)
        if not self.record or st.last_recorded is None:
            return None
        return Recording(keys, st.last_recorded, self.sc.step_deg)

    def close(self):
        for u in self.units:
            if not u.pooled:
                u.fmu.freeInstance()


@dataclass
class _ReplayPlan:
    inputs: list  # per slow step: slow unit -> its handover inputs (means)
    pushed: list  # per slow unit: (value references, keys taken from the latest values)
    fast_sums: dict  # fast unit -> sum of its outputs over the reference cycle
    end: dict  # fast unit -> its outputs at the cycle's end


def _cycle_difference(a, b, keys, index):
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


def run(scenario: Scenario, fmu_dir="fmus", cycles=None, progress=True, save=None, resume=None,
        trace_cycles=None, opener=None, driver=None, record=(), paths=None, record_whole=False):
    """Step the scenario's units for ``cycles`` engine cycles.

    Parameters
    ----------
    save : path, optional
        Write the run's state there at the end (``resume`` continues from it).
    resume : path, optional
        Continue a saved run of the same scenario up to ``cycles``.
    trace_cycles : int, optional
        Keep crank-angle traces of the last so many cycles (default: all when the run has
        at most 4 cycles, else the last 2).
    driver, record, record_whole
        See :class:`Master`; the recording of ``record`` is returned as ``recording``.
    paths : dict, optional
        Unit -> FMU file (default: ``fmu_dir/<unit>.fmu``).

    Returns
    -------
    dict
        ``columns``: ``time`` [s] and one array per unit output (SI) over the traced steps;
        ``units``: name -> unit; ``cycles``: one dict per cycle of mean values (and
        ``name@end``, the value at its end); ``events``: (cycle, text) of the switches.
    """
    cycles = scenario.cycles if cycles is None else cycles
    trace_cycles = (cycles if cycles <= 4 else 2) if trace_cycles is None else trace_cycles
    master = Master(scenario, fmu_dir, opener, driver, record, paths, record_whole)
    try:
        master.initialize()
        if resume:
            master.restore(resume)
        st = master.state
        st.clock = time.perf_counter()
        n_steps = cycles * master.steps_per_cycle
        first_traced = n_steps - trace_cycles * master.steps_per_cycle
        if not resume and first_traced <= 0:
            st.traces.append((0.0, dict(st.latest)))
        bar = tqdm(total=cycles, initial=st.cycle, unit="cycle", disable=not progress,
                   desc=scenario.path.stem)
        while st.step < n_steps:
            done = st.cycle
            if (master.can_replay_cycle()
                    and st.step + master.steps_per_cycle <= max(first_traced, 0)):
                master.replay_cycle()
            else:
                master.advance()
            if st.step > first_traced:
                st.traces.append((st.step * master.h, dict(st.latest)))
            if st.cycle > done:
                bar.update(1)
                bar.set_postfix(_progress(st, master.h * master.steps_per_cycle,
                                          scenario.report.get("loc", {})))
        bar.close()
        if save:
            master.save(save)
        for u in master.units:
            u.fmu.terminate()
        result = _result(master)
        result["recording"] = master.recording()
    finally:
        master.close()
    return result


def _progress(st, cycle_time, loc_sources):
    row = st.rows[-1]
    loc = sum(row.get(tuple(key.split(".")), 0.0) for key in loc_sources.values())
    return {"t": f"{st.cycle * cycle_time:.2f} s", "LOC": f"{loc * 3.6e6:.3g} g/h",
            "mode": "replay" if st.replaying else "step"}


def _result(master):
    st = master.state
    traces = st.traces
    columns = {"time": np.array([t for t, _ in traces])}
    units = {"time": "s"}
    for u in master.units:
        for o in u.outputs:
            columns[f"{u.name}.{o}"] = np.array([snap.get((u.name, o), np.nan) for _, snap in traces])
            units[f"{u.name}.{o}"] = u.variables[o].unit or "1"
    rows = [{f"{u}.{o}": v for (u, o), v in row.items()} for row in st.rows]
    return {"columns": columns, "units": units, "cycles": rows, "events": list(st.events),
            "iterations_used": st.iterations_used, "residual": st.residual,
            "unconverged_steps": st.unconverged_steps, "cycle_seconds": list(st.cycle_seconds)}
