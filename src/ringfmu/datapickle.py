"""Pickles that can only hold data: an unpickler that resolves an allow-list of globals
(builtin scalars and containers, numpy arrays and dtypes, the dataclasses named by the
caller or living under a module prefix it names) and refuses every other one before
anything of the stream runs.  FMU states, saved runs and the sweep's baseline travel
between people and tools; loading one must never execute code."""
from __future__ import annotations

import dataclasses
import io
import pickle

_ALLOWED = {
    ("builtins", n) for n in ("bool", "int", "float", "complex", "str", "bytes", "bytearray",
                              "set", "frozenset", "slice")
} | {
    ("collections", "OrderedDict"), ("uuid", "UUID"), ("numpy", "dtype"), ("numpy", "ndarray"),
    *((m, n) for m in ("numpy._core.multiarray", "numpy.core.multiarray")
      for n in ("_reconstruct", "scalar")),
    ("numpy._core.numeric", "_frombuffer"), ("numpy.core.numeric", "_frombuffer"),
}


class UnsafePickle(ValueError):
    """The bytes name a global outside the allow-list, or are no pickle at all."""


class _DataOnly(pickle.Unpickler):
    def __init__(self, data: bytes, classes, prefix):
        super().__init__(io.BytesIO(data))
        self.classes = {(c.__module__, c.__qualname__) for c in classes}
        self.prefix = prefix

    def find_class(self, module, name):
        if (module, name) in _ALLOWED or (module, name) in self.classes:
            return super().find_class(module, name)
        if self.prefix and module.startswith(self.prefix):
            obj = super().find_class(module, name)
            if isinstance(obj, type) and dataclasses.is_dataclass(obj):
                return obj
        raise UnsafePickle(f"they name {module}.{name}, which is not data this file may hold "
                           f"(numbers, strings, arrays and the project's own data classes)")


def loads(data: bytes, classes=(), prefix: str | None = None):
    """Unpickle ``data`` allowing only data: ``classes`` (dataclasses to accept) and the
    dataclasses of modules under ``prefix``; UnsafePickle for anything else."""
    try:
        return _DataOnly(bytes(data), classes, prefix).load()
    except UnsafePickle:
        raise
    except Exception as err:  # truncated, corrupt or not a pickle at all
        raise UnsafePickle(f"they cannot be read ({type(err).__name__}: {err})") from None


def dumps(obj) -> bytes:
    return pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
