"""Observers (libcosim's term) of a run: the per-cycle statistics (mean of every output,
its value at the cycle's end, the cycle's wall time) and the recorded units."""
from __future__ import annotations

import time

from .recording import Recording


class CycleStatistics:
    def __init__(self, keys: dict, slow_names):
        self.keys, self.slow_names = keys, slow_names

    def after_step(self, st):
        """The fast step's outputs into the cycle sums (slow units sum at their own step)."""
        for name, values in st.arrays.items():
            if name in self.slow_names:
                continue
            total = st.cycle_sum.get(name)
            st.cycle_sum[name] = values.copy() if total is None else total + values

    def end_of_cycle(self, st):
        row = {key: v / st.cycle_steps for name, total in st.cycle_sum.items()
               for key, v in zip(self.keys[name], total)}
        row.update({(u, f"{o}@end"): v for (u, o), v in st.latest.items()})
        st.rows.append(row)
        st.cycle_sum, st.cycle_steps = {}, 0
        st.cycle += 1
        now = time.perf_counter()
        st.cycle_seconds.append(now - (st.clock or now))
        st.clock = now


class UnitRecorder:
    """The outputs of the ``names`` units after every step: their last complete cycle, or
    with ``whole`` the run from initialization."""

    def __init__(self, names, whole: bool, keys: dict, step_deg: float):
        self.names, self.whole, self.step_deg = tuple(names), whole, step_deg
        self.keys = {n: [o for _, o in keys[n]] for n in self.names}

    def start(self, st):
        if self.names:
            st.record_start = {name: st.arrays[name].copy() for name in self.names}

    def after_step(self, st):
        if self.names:
            st.recorded.append({name: st.arrays[name].copy() for name in self.names})

    def end_of_cycle(self, st):
        if self.names and not self.whole:
            st.last_recorded, st.recorded = st.recorded, []

    def recording(self, st) -> Recording | None:
        if self.names and self.whole:
            return Recording(self.keys, list(st.recorded), self.step_deg, st.record_start)
        if not self.names or st.last_recorded is None:
            return None
        return Recording(self.keys, st.last_recorded, self.step_deg)
