"""`ringfmu build`: one self-contained FMI 2.0 co-simulation FMU per unit.

Each FMU holds
* ``modelDescription.xml`` derived from the unit's declared interface;
* ``binaries/linux64/<id>.so`` compiled here from ``native/ringfmu_fmi2.c`` (it finds
  the host's Python, or opens the build environment's libpython in a plain C host);
* ``resources/``: the entry module, the unit's trained weights from ``models/`` (if
  any), pythonfmu's Python sources, and ringfmu's
  ``physics`` and ``fmi`` layers copied under a private package name per unit and
  build (``ringfmu_<unit>_<hash>``), so the unit runs where ringfmu is not installed
  and FMUs of different units or builds never share modules in one process.
"""
from __future__ import annotations

import hashlib
import os
import site
import subprocess
import sys
import sysconfig
import tempfile
import uuid
import zipfile
from pathlib import Path

import fmpy
import pythonfmu

from .. import MODELS  # trained weights a unit may ship (resource_files)
from .catalog import UNITS
from . import reference_cases
from .documentation import index_html
from .model_description import model_description

PACKAGE = Path(__file__).resolve().parents[1]  # src/ringfmu
#: the reference results of the units alone (a source checkout's tests/reference)
REFERENCE = PACKAGE.parents[1] / "tests" / "reference"
NATIVE = Path(__file__).with_name("native") / "ringfmu_fmi2.c"
FMI_HEADERS = Path(fmpy.__file__).with_name("c-code")
_GUID_NAMESPACE = uuid.UUID("6f1c2a40-1b9e-4a51-9d55-2f7c3e5b8a10")


def _code_files() -> list[Path]:
    """The ringfmu sources a unit needs at run time: package root, units, datapickle,
    physics, fmi."""
    files = [PACKAGE / "__init__.py", PACKAGE / "units.py", PACKAGE / "datapickle.py"]
    for sub in ("physics", "fmi"):
        files += sorted(p for p in (PACKAGE / sub).rglob("*.py")
                        if "__pycache__" not in p.parts and p.name != "build.py")
    return files


def _python_config() -> dict:
    """Where the build environment's interpreter lives, for a plain C host."""
    libdir = sysconfig.get_config_var("LIBDIR") or ""
    soname = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY") or ""
    libpython = Path(libdir) / soname
    if not libpython.is_file():  # e.g. a venv of a shared build: ask the running process
        libpython = Path(soname)
    sitedirs = [d for d in site.getsitepackages() if Path(d).is_dir()]
    return {"libpython": str(libpython), "home": sys.base_prefix, "sitedirs": sitedirs}


def build_id() -> str:
    """Hash of everything that goes into the FMUs: sources, binary, environment."""
    h = hashlib.sha256()
    for f in _code_files() + [NATIVE]:
        h.update(str(f.relative_to(PACKAGE)).encode())
        h.update(f.read_bytes())
    for name in sorted({n for cls in UNITS.values() for n in getattr(cls, "resource_files", ())}):
        h.update(name.encode())
        h.update((MODELS / name).read_bytes())
    for name in sorted(UNITS):  # the reference results go into the documentation
        ref = REFERENCE / f"{name}.csv"
        if ref.is_file():
            h.update(ref.read_bytes())
    h.update(repr(sorted(_python_config().items())).encode())
    h.update(pythonfmu.__version__.encode())
    return h.hexdigest()[:12]


def _c_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def compile_binary(dest: Path) -> Path:
    """Compile the FMI binary with gcc; returns the shared library's path."""
    cfg = _python_config()
    out = dest / "ringfmu_fmi2.so"
    cmd = ["gcc", "-shared", "-fPIC", "-O2", "-std=c11", "-Wall", "-Wextra",
           "-Wno-unused-parameter", f"-I{FMI_HEADERS}",
           f"-DRINGFMU_LIBPYTHON={_c_string(cfg['libpython'])}",
           f"-DRINGFMU_PYTHONHOME={_c_string(cfg['home'])}",
           f"-DRINGFMU_SITEDIRS={_c_string(repr(cfg['sitedirs']))}",
           str(NATIVE), "-o", str(out), "-ldl", "-lpthread"]
    try:
        subprocess.run(cmd, check=True, capture_output=True, text=True)
    except FileNotFoundError as err:
        raise RuntimeError("gcc is needed to build the FMU binary (apt-get install gcc)") from err
    except subprocess.CalledProcessError as err:
        raise RuntimeError(f"compiling {NATIVE.name} failed:\n{err.stderr}") from err
    return out


def _entry_module(name: str, module: str, package: str, guid: str) -> str:
    return (f'"""FMU entry point of {name}, written by `ringfmu build`.\n\n'
            f'pythonfmu-style loaders look for a line "class X(Fmi2Slave):"; the alias keeps it.\n\n'
            f"The unit's package is imported from a copy in the user cache named by this build\n"
            f"(``$RINGFMU_CACHE/units`` or ``~/.cache/ringfmu/units``), where its compiled\n"
            f"kernels are kept: every host unpacks an FMU into a new folder, and a cache beside\n"
            f"the sources there would be compiled anew each time.  Where the cache cannot be\n"
            f"written, the package runs from this folder.\n"
            f'"""\n'
            f"import os as _os\n"
            f"import shutil as _shutil\n"
            f"import sys as _sys\n"
            f"import tempfile as _tempfile\n"
            f"from pathlib import Path as _Path\n\n\n"
            f"def _stable_copy(package):\n"
            f"    here = _Path(__file__).resolve().parent\n"
            f"    root = _Path(_os.environ.get('RINGFMU_CACHE') or _Path.home() / '.cache' / 'ringfmu') / 'units'\n"
            f"    if not (root / package).is_dir():  # copied once per build, complete when renamed\n"
            f"        root.mkdir(parents=True, exist_ok=True)\n"
            f"        tmp = _Path(_tempfile.mkdtemp(prefix='.' + package + '-', dir=root))\n"
            f"        _shutil.copytree(here / package, tmp / package,\n"
            f"                         ignore=_shutil.ignore_patterns('__pycache__'))\n"
            f"        try:\n"
            f"            _os.rename(tmp / package, root / package)\n"
            f"        except OSError:  # another process put it in place first\n"
            f"            pass\n"
            f"        _shutil.rmtree(tmp, ignore_errors=True)\n"
            f"    # first on the path even when another FMU of this process put it there and its\n"
            f"    # host then put that FMU's resources before it (the package is in both)\n"
            f"    _sys.path[:] = [str(root)] + [p for p in _sys.path if p != str(root)]\n\n\n"
            f"try:\n"
            f"    _stable_copy({package!r})\n"
            f"except Exception:  # no home, no writable cache: the kernels compile in the unpacked FMU\n"
            f"    pass\n\n"
            f"from {package}.fmi.slaves.{module} import {name} as Fmi2Slave  # noqa: E402\n\n\n"
            f"class {name}(Fmi2Slave):\n"
            f"    fmu_guid = {guid!r}\n")


def build_unit(name: str, dest: Path, binary: Path, bid: str) -> Path:
    """Write ``dest/<name>.fmu``."""
    cls = UNITS[name]
    # private names per unit and build: sys.modules caches them per process, and a
    # package must not be shared with another FMU whose extraction folder may vanish
    package = f"ringfmu_{name}_{bid}"
    entry = f"{name}_{bid}"
    guid = "{" + str(uuid.uuid5(_GUID_NAMESPACE, f"{name}:{bid}")) + "}"
    tool = f"ringfmu {bid} (slave base: pythonfmu {pythonfmu.__version__})"
    module = sys.modules[cls.__module__].__name__.rsplit(".", 1)[1]
    path = dest / f"{name}.fmu"
    # written beside, renamed into place: a concurrent run or a killed build never
    # leaves a half-written .fmu where a reader finds it
    fd, tmp = tempfile.mkstemp(prefix=f".{name}-", suffix=".fmu.tmp", dir=dest)
    os.close(fd)
    try:
        _write_fmu(Path(tmp), cls, name, binary, package, entry, guid, tool, module)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _write_fmu(path, cls, name, binary, package, entry, guid, tool, module):
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", model_description(cls, guid, tool))
        case = reference_cases.cases().get(name, {})
        ref = REFERENCE / f"{name}.csv"
        z.writestr("documentation/index.html", index_html(cls, case, ref.is_file()))
        if "input" in case:  # the reference run, for any tool to repeat
            z.writestr(f"documentation/{name}_in.csv", _csv(case["input"]))
        if ref.is_file():
            z.write(ref, f"documentation/{name}_ref.csv")
        z.write(binary, f"binaries/linux64/{name}.so")
        z.writestr("resources/slavemodule.txt", f"{entry}\n{name}\n")
        z.writestr(f"resources/{entry}.py", _entry_module(name, module, package, guid))
        for f in _code_files():
            z.write(f, f"resources/{package}/{f.relative_to(PACKAGE)}")
        for res in getattr(cls, "resource_files", ()):
            z.write(MODELS / res, f"resources/{res}")
        for f in sorted(Path(pythonfmu.__file__).parent.glob("*.py")):
            z.write(f, f"resources/pythonfmu/{f.name}")


def _csv(table) -> str:
    """A structured array as CSV with a header, full precision."""
    names = table.dtype.names
    rows = (",".join(repr(float(v)) for v in row) for row in table)
    return ",".join(names) + "\n" + "\n".join(rows) + "\n"


def is_current(path: Path) -> bool:
    """True when the FMU at ``path`` was built from the present sources."""
    if not path.is_file():
        return False
    try:
        with zipfile.ZipFile(path) as z:
            return f"resources/{path.stem}_{build_id()}.py" in z.namelist()
    except (zipfile.BadZipFile, OSError):  # truncated by a killed build: built anew
        return False


def build(dest="fmus", names=None) -> list[Path]:
    """Build the FMUs of ``names`` (default: every unit) into ``dest``."""
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    bid = build_id()
    with tempfile.TemporaryDirectory(prefix="ringfmu_build_") as tmp:
        binary = compile_binary(Path(tmp))
        return [build_unit(n, dest, binary, bid) for n in (names or UNITS)]


def ensure_built(dest="fmus", names=None) -> dict[str, Path]:
    """Paths of the FMUs, rebuilding those that are missing or stale."""
    dest = Path(dest)
    names = list(names or UNITS)
    stale = [n for n in names if not is_current(dest / f"{n}.fmu")]
    if stale:
        build(dest, stale)
    return {n: dest / f"{n}.fmu" for n in names}
