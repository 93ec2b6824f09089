"""The co-simulation algorithm (libcosim's term): fixed-step Gauss-Seidel over the fast
units in coupling order; with ``iterations`` > 1, the feedback loop (the units from the
first one fed back to the last one feeding back) repeated from saved FMU states until
the fed-back signals change by less than ``iteration_tol`` (relative)."""
from __future__ import annotations

import numpy as np


class GaussSeidel:
    def __init__(self, execution, fast: list, h: float, iterations: int = 1, tol: float = 1e-6):
        self.ex, self.fast, self.h = execution, fast, h
        self.iterations, self.tol = iterations, tol
        pos = {u.name: i for i, u in enumerate(fast)}
        lag = [(s.name, o, d.name) for s, o, d, _ in execution.links
               if s.name in pos and d.name in pos and pos[s.name] >= pos[d.name]]
        #: the signals a unit earlier in the order takes from a later one (one step late)
        self.feedback = sorted({(s, o) for s, o, _ in lag})
        self.loop = (fast[min(pos[d] for _, _, d in lag):max(pos[s] for s, _, _ in lag) + 1]
                     if lag else [])

    def sweep(self, st):
        """One step of every fast unit; ``st``: the master's state (latest values, the
        iteration statistics)."""
        ex = self.ex
        loop = self.loop if self.iterations > 1 else []
        for u in self.fast:
            if u is (loop[0] if loop else None):
                break
            ex.push(u, st.latest)
            ex.step(u, self.h)
        if not loop:
            return
        saved = [(u.fmu.getFMUstate(), u.time) for u in loop]
        previous, change = None, float("inf")
        for it in range(self.iterations):
            if it:
                for u, (s, t) in zip(loop, saved):
                    u.fmu.setFMUstate(s)
                    u.time = t
            for u in loop:
                ex.push(u, st.latest)
                ex.step(u, self.h)
            values = np.array([st.latest[k] for k in self.feedback])
            st.feedback_scale = np.maximum(st.feedback_scale, np.abs(values))
            if previous is not None:  # change relative to each signal's largest value so far
                change = float(np.max(np.abs(values - previous) / np.maximum(st.feedback_scale, 1e-300)))
                if change <= self.tol:
                    break
            previous = values
        else:  # the limit was reached
            st.residual = max(st.residual, change)
            st.unconverged_steps += 1
        st.iterations_used = max(st.iterations_used, it + 1)
        for u, (s, _) in zip(loop, saved):
            u.fmu.freeFMUstate(s)
        for u in self.fast[self.fast.index(loop[-1]) + 1:]:
            ex.push(u, st.latest)
            ex.step(u, self.h)
