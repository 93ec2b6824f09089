"""Sweep results on disk as they arrive: one JSON line per finished arrangement (or per
failure), flushed and synced, so an interrupted sweep resumes where it stopped; the
baseline stage beside it."""
from __future__ import annotations

import json
import os
from pathlib import Path

from .. import datapickle
from ..master.recording import Recording


class Store:
    """``results.jsonl`` (arrangements), ``failures.jsonl``, ``baseline.pkl`` in a folder."""

    def __init__(self, folder, meta: dict):
        self.folder, self.meta = Path(folder), meta
        self.folder.mkdir(parents=True, exist_ok=True)
        meta_path = self.folder / "sweep.json"
        if meta_path.exists():
            old = json.loads(meta_path.read_text())
            if old != meta:
                what = ("other scenario contents or FMUs" if old.get("digest") != meta.get("digest")
                        else f"other settings ({old.get('settings')})")
                raise ValueError(f"{self.folder} holds a sweep of {old.get('scenario')} with {what}; "
                                 f"use another --out or remove it to start anew")
        else:
            meta_path.write_text(json.dumps(meta, indent=1))
        self.results_path = self.folder / "results.jsonl"
        self.failures_path = self.folder / "failures.jsonl"
        self.baseline_path = self.folder / "baseline.pkl"

    @classmethod
    def existing(cls, folder) -> "Store":
        """A finished or interrupted sweep's folder, to read; FileNotFoundError without one."""
        meta_path = Path(folder) / "sweep.json"
        if not meta_path.exists():
            raise FileNotFoundError(f"{folder} holds no sweep (no sweep.json): run ringfmu sweep "
                                    f"on the scenario first, or name its folder")
        return cls(folder, json.loads(meta_path.read_text()))

    def results(self) -> dict:
        """Finished arrangements by key (a line cut off by a crash is ignored)."""
        out = {}
        if self.results_path.exists():
            for line in self.results_path.read_text().splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue
                if isinstance(row, dict) and isinstance(row.get("key"), str):
                    out[row["key"]] = row
        return out

    def failures(self) -> list:
        if not self.failures_path.exists():
            return []
        return [json.loads(line) for line in self.failures_path.read_text().splitlines() if line]

    def _append(self, path, row):
        torn = path.exists() and path.stat().st_size and path.read_bytes()[-1:] != b"\n"
        with path.open("a") as f:
            # a line cut off by a crash stays alone on its line: the next one starts anew
            f.write(("\n" if torn else "") + json.dumps(row) + "\n")
            f.flush()
            os.fsync(f.fileno())

    def add(self, row):
        self._append(self.results_path, row)

    def fail(self, key, error: str):
        self._append(self.failures_path, {"key": key, "error": error})

    def baseline(self):
        """Stage A's results, read as data only (``datapickle``); a corrupt file is one
        line naming it."""
        if not self.baseline_path.exists():
            return None
        try:
            return datapickle.loads(self.baseline_path.read_bytes(), classes=(Recording,))
        except datapickle.UnsafePickle as err:
            raise ValueError(f"{self.baseline_path} is not a sweep baseline: {err}; remove it "
                             f"to compute the baseline anew") from None

    def save_baseline(self, base):
        tmp = self.baseline_path.with_suffix(".tmp")
        tmp.write_bytes(datapickle.dumps(base))
        tmp.replace(self.baseline_path)
