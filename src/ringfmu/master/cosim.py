"""Fixed-step co-simulation of the units through FMI (fmpy low-level API), built the way
libcosim is: an :class:`~.execution.Execution` (the units and their links), an
algorithm (:class:`~.algorithm.GaussSeidel`, with fixed-point iteration as an option),
stepping strategies around it (:class:`~.strategies.MultiRate` and
:class:`~.strategies.PeriodicReplay`), observers (:mod:`.observers`: cycle statistics,
recorded units; traces are kept by :func:`run`) and a recorded driver as a source
(:class:`~.recording.Recording`).

The master reaches the units only through FMI calls, so whatever it does a third-party
co-simulation tool could do as well.  The communication step is a fixed crank angle.

A run can be saved (every unit's serialized FMU state plus the master's own state) and
resumed; the resumed run equals the uninterrupted one.
"""
from __future__ import annotations

import hashlib
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from .. import datapickle
from .algorithm import GaussSeidel
from .execution import Execution, Unit, _open, fmu_paths, prepare  # noqa: F401 (the master's API)
from .observers import CycleStatistics, UnitRecorder
from .recording import Recording, averaged, merged  # noqa: F401 (the master's API)
from .scenario import Scenario
from .strategies import Equilibrium, MultiRate, PeriodicReplay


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
    settle_cycle: int | None = None  # cycle at whose end the slow units were told to settle


SAVE_FORMAT = 1


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a run; the message says what was kept."""


class _BetweenSteps(KeyboardInterrupt):
    pass


class _CtrlC:
    """While a run steps, the first Ctrl-C is noted and the run stops after the step it
    interrupts (a KeyboardInterrupt raised inside an FMU's Python would fail that FMI
    call instead); a second one interrupts at once.  Main thread only."""

    def __init__(self):
        self.pressed, self._old = False, None

    def _note(self, signum, frame):
        if self.pressed:
            raise KeyboardInterrupt
        self.pressed = True

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, self._note)
        return self

    def __exit__(self, *exc):
        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)
            self._old = None


class Master:
    """The units of a scenario, their coupling and the stepping rules."""

    def __init__(self, scenario: Scenario, fmu_dir="fmus", opener=None, driver: Recording | None = None,
                 record=(), paths=None, record_whole=False, equilibrium=None):
        """``driver``: a recording of units that are not stepped; their outputs are
        replayed to the scenario's units step by step (a subsystem run in the periodic
        state of the rest, or in a recorded run of them).  ``record``: units whose last
        complete cycle is kept, or with ``record_whole`` every step from initialization.
        ``equilibrium``: a tolerance to run to the slow units' periodic state
        (:class:`~.strategies.Equilibrium`), None for a run of so many cycles."""
        self.sc = scenario
        self.driver = driver
        if driver is not None and abs(driver.step_deg - scenario.step_deg) > 1e-12:
            raise ValueError(f"driver recorded at {driver.step_deg:g} deg cannot drive a run at "
                             f"{scenario.step_deg:g} deg")
        paths = self.paths = paths or fmu_paths(fmu_dir, scenario.units, scenario.fmu_files)
        opener = opener or _open  # a test may put an in-process reference behind the same calls
        self.units: list[Unit] = [opener(name, str(paths[name]), scenario.start_values[name])
                                  for name in scenario.units]
        self.ex = Execution(self.units, scenario.connections, driver.keys if driver else None)
        self.h = np.radians(scenario.step_deg) / scenario.speed
        self.steps_per_cycle = int(round(720.0 / scenario.step_deg))
        self.rates = MultiRate(self.ex, scenario.slow_units, self.h,
                               max(1, int(round(scenario.slow_step_deg / scenario.step_deg))),
                               self.steps_per_cycle, scenario.slow_step_deg, scenario.step_deg)
        self.algorithm = GaussSeidel(self.ex, self.rates.fast, self.h, scenario.iterations,
                                     scenario.iteration_tol)
        self.stats = CycleStatistics(self.ex.keys, self.rates.slow_names)
        self.recorder = UnitRecorder(record, record_whole, self.ex.keys, scenario.step_deg)
        self.replay = PeriodicReplay(self, scenario.replay, scenario.periodic_tol,
                                     scenario.check_every)
        self.equilibrium = Equilibrium(self, equilibrium is not None, equilibrium or 0.0,
                                       scenario.report.get("loc", {}).values())
        self.state = MasterState()
        self._digest = None

    @property
    def state(self) -> MasterState:
        return self._state

    @state.setter
    def state(self, st: MasterState):
        self._state = self.ex.state = st

    def initialize(self):
        if self.driver is not None:
            self.ex.apply(self.driver.at_start())
        self.ex.initialize()
        self.recorder.start(self.state)

    def advance(self):
        """One fast step: driven units, the fast units (stepped or replayed), the slow
        units on their step, the observers."""
        st = self.state
        k = st.step % self.steps_per_cycle
        if self.driver is not None:
            self.ex.apply(self.driver.steps[st.step % len(self.driver.steps)])
        self.replay.fast_step(st, k)
        self.rates.after_fast_step(st)
        self.stats.after_step(st)
        self.recorder.after_step(st)
        st.cycle_steps += 1
        st.step += 1
        if st.step % self.steps_per_cycle == 0:
            self.end_of_cycle()

    def can_replay_cycle(self) -> bool:
        return self.replay.can_replay_cycle()

    def replay_cycle(self):
        self.replay.replay_cycle()

    def end_of_cycle(self):
        st = self.state
        self.stats.end_of_cycle(st)
        self.recorder.end_of_cycle(st)
        self.replay.end_of_cycle(st)
        self.equilibrium.end_of_cycle(st)

    # --- save and resume ---------------------------------------------------------------
    def digest(self) -> dict:
        """What a saved run belongs to: the scenario's contents and every FMU's bytes
        (hashed once per run: ``--save-every`` saves each cycle)."""
        if self._digest is None:
            self._digest = {"scenario": self.sc.digest, "step_deg": self.sc.step_deg,
                            "fmus": {u: hashlib.sha256(Path(p).read_bytes()).hexdigest()
                                     for u, p in sorted(self.paths.items())}}
        return self._digest

    def save(self, path):
        """The run's state, written whole (a temporary file renamed into place)."""
        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_bytes(datapickle.dumps({"format": SAVE_FORMAT, "name": self.sc.path.name,
                                          "digest": self.digest(), "units": self.ex.fmu_states(),
                                          "master": self.state}))
        tmp.replace(path)

    def restore(self, path):
        """Continue a saved run; refused (one line) unless it was saved from this scenario's
        contents and these FMUs.  The file is read as data only (``datapickle``)."""
        try:
            data = datapickle.loads(Path(path).read_bytes(), classes=(MasterState,))
        except OSError as err:
            raise ValueError(f"{path}: cannot read the saved run ({err.strerror})") from None
        except datapickle.UnsafePickle as err:
            raise ValueError(f"{path} is not a saved ringfmu run: {err}") from None
        if not (isinstance(data, dict) and data.get("format") == SAVE_FORMAT
                and isinstance(data.get("master"), MasterState)):
            raise ValueError(f"{path} is not a saved ringfmu run of format {SAVE_FORMAT}")
        if data["digest"] != self.digest():
            raise ValueError(f"{path} was saved from {data['name']} with other scenario contents, "
                             f"step or FMUs than {self.sc.path.name} has now; resume it with the "
                             f"scenario and FMUs it was saved with")
        self.ex.set_fmu_states(data["units"])
        self.state = data["master"]

    def recording(self) -> Recording | None:
        """The last complete cycle of the ``record`` units, or with ``record_whole`` the
        run from initialization."""
        return self.recorder.recording(self.state)

    def close(self):
        self.ex.close()


def run(scenario: Scenario, fmu_dir="fmus", cycles=None, progress=True, save=None, resume=None,
        trace_cycles=None, opener=None, driver=None, record=(), paths=None, record_whole=False,
        save_every=None, on_result=None, until=None, equilibrium=None):
    """Step the scenario's units for ``cycles`` engine cycles (or fewer, see ``until``).

    Parameters
    ----------
    save : path, optional
        Write the run's state there at the end (``resume`` continues from it), every
        ``save_every`` cycles on the way, and when the run is interrupted (Ctrl-C).
    on_result : callable, optional
        Called with the result before the state is saved (results are written first).
    until : callable, optional
        Called after each cycle with the number of cycles done and the last (up to)
        three cycles' means (dicts keyed ``unit.output``, as ``cycles`` in the result);
        the run stops when it returns true (a periodic state reached), else after
        ``cycles``.
    resume : path, optional
        Continue a saved run of the same scenario up to ``cycles``.
    equilibrium : float, optional
        Run to the slow units' periodic state instead, within this tolerance, in at most
        ``cycles`` (:class:`~.strategies.Equilibrium`); ValueError when not reached.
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
    master = Master(scenario, fmu_dir, opener, driver, record, paths, record_whole, equilibrium)
    ctrl_c = _CtrlC()
    try:
        ctrl_c.__enter__()
        master.initialize()
        if resume:
            master.restore(resume)
            if master.state.cycle >= cycles:
                raise ValueError(f"{resume} holds {master.state.cycle} cycles already: nothing to "
                                 f"do for {cycles} cycles (ask for more)")
        st = master.state
        st.clock = time.perf_counter()
        n_steps = cycles * master.steps_per_cycle
        first_traced = n_steps - trace_cycles * master.steps_per_cycle
        if not resume and first_traced <= 0:
            st.traces.append((0.0, dict(st.latest)))
        bar = tqdm(total=cycles, initial=st.cycle, unit="cycle", disable=not progress,
                   desc=scenario.path.stem)
        while st.step < n_steps:
            if ctrl_c.pressed:  # stopped between two steps, where the state is whole
                raise _BetweenSteps
            done = st.cycle
            # a run to equilibrium traces the cycles after the settle (its last ones)
            settled = equilibrium is not None and st.settle_cycle is not None
            if (master.can_replay_cycle() and not settled
                    and st.step + master.steps_per_cycle <= max(first_traced, 0)):
                master.replay_cycle()
            else:
                master.advance()
            if st.step > first_traced or settled:
                st.traces.append((st.step * master.h, dict(st.latest)))
                del st.traces[:-trace_cycles * master.steps_per_cycle - 1]
            if st.cycle > done:
                bar.update(1)
                bar.set_postfix(_progress(st, master.h * master.steps_per_cycle,
                                          scenario.report.get("loc", {})))
                if save and save_every and st.cycle % save_every == 0 and st.step < n_steps:
                    master.save(save)
                if until and until(st.cycle, [{f"{u}.{o}": v for (u, o), v in row.items()}
                                              for row in st.rows[-3:]]):
                    break
                if master.equilibrium.reached(st):
                    st.events.append((st.cycle, "equilibrium: LOC by mechanism repeats within "
                                                f"{equilibrium:g}"))
                    break
        bar.close()
        result = _result(master)
        result["recording"] = master.recording()
        try:
            if on_result:
                on_result(result)
        finally:  # the state is kept even if writing the results failed
            if save:
                master.save(save)
        for u in master.units:
            u.fmu.terminate()
        if equilibrium is not None and not master.equilibrium.reached(st):
            when = ("the slow units settled at cycle " + str(st.settle_cycle + 1)
                    if st.settle_cycle is not None else "the fast units never repeated, replay "
                    "did not start")
            raise ValueError(f"--equilibrium: no periodic state within {cycles} cycles ({when}); "
                             f"the cycles run are written; valid: more --cycles")
    except KeyboardInterrupt as err:
        ctrl_c.__exit__()
        if save and isinstance(err, _BetweenSteps):  # the state is whole: keep it
            master.save(save)
            raise Interrupted(f"interrupted at cycle {master.state.cycle}, step "
                              f"{master.state.step}; the run is saved in {save} (continue it "
                              f"with --resume {save})") from None
        raise Interrupted(f"interrupted at cycle {master.state.cycle}; nothing saved ("
                          + ("--save F keeps a run)" if not save else "stopped inside a step)")) from None
    finally:
        ctrl_c.__exit__()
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
