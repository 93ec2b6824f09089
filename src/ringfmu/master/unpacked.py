"""Where the master and the sweep workers unpack FMUs: one folder per FMU content,
kept between runs.

A unit's compiled kernels (numba, ``physics/*_kernel.py``) are cached beside their
source in the unpacked FMU; unpacking every run into a fresh folder threw that cache
away and cost some 20 s of compilation per run.  The folder is named by the SHA-1 of
the FMU file, so a rebuilt FMU gets a new one; a folder is complete once renamed into
place (concurrent processes each unpack into their own temporary folder, the first
rename wins).  Root: ``$RINGFMU_CACHE`` or ``~/.cache/ringfmu``.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
from pathlib import Path

from fmpy import extract


def cache_root() -> Path:
    return Path(os.environ.get("RINGFMU_CACHE") or Path.home() / ".cache" / "ringfmu") / "fmus"


def unpacked(path) -> str:
    """Folder holding the unpacked FMU ``path`` (unpacked now if it is not yet)."""
    path = Path(path)
    digest = hashlib.sha1(path.read_bytes()).hexdigest()[:20]
    target = cache_root() / f"{path.stem}-{digest}"
    if not target.is_dir():
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = tempfile.mkdtemp(prefix=f".{path.stem}-", dir=target.parent)
        extract(str(path), unzipdir=tmp)
        try:
            os.rename(tmp, target)
        except OSError:  # another process put it in place first
            shutil.rmtree(tmp, ignore_errors=True)
    return str(target)
