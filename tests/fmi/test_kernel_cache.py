"""Compiled kernels survive a fresh extraction: every host unpacks an FMU into a new
folder, and the unit's package runs from a copy in the user cache named by its build,
where numba keeps what it compiled.  The first step says which it was, and how long."""
import subprocess
import sys
import textwrap
from pathlib import Path

# a fresh process per extraction (a package is imported once per process), as hosts do
SCRIPT = textwrap.dedent("""
    import sys, tempfile
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
    from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: print(msg.decode()))
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    for path in sys.argv[1:]:  # several FMUs in one process, as a master loads them
        md = read_model_description(path)
        folder = extract(path, unzipdir=tempfile.mkdtemp())
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=folder,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="u")
        fmu.instantiate(loggingOn=True, callbacks=cb)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 1e-4)
        fmu.doStep(1e-4, 1e-4)
        fmu.terminate()
        fmu.freeInstance()
        print("EXTRACTED", folder)
""")


def _run(fmus, cache):
    """The kernel reports and the unpacked folders of FMUs loaded in one fresh process."""
    out = subprocess.run([sys.executable, "-c", SCRIPT, *map(str, fmus)], capture_output=True,
                         text=True, env={"RINGFMU_CACHE": str(cache), "PATH": "/usr/bin:/bin"},
                         timeout=600)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    return ([ln for ln in lines if "numba kernels" in ln],
            [ln.split(" ", 1)[1] for ln in lines if ln.startswith("EXTRACTED ")])


def test_a_second_extraction_loads_the_kernels_the_first_compiled(fmu_dir, tmp_path):
    fmu = fmu_dir / "LinerVaporization.fmu"
    cache = tmp_path / "cache"
    first, (folder1,) = _run([fmu], cache)
    second, (folder2,) = _run([fmu], cache)
    assert len(first) == 1 and "compiled (cached for the next extraction" in first[0], first
    assert len(second) == 1 and "loaded from the cache" in second[0], second
    units = cache / "units"
    assert str(units) in first[0] and any(units.rglob("*.nbi"))
    # nothing compiled into either unpacked folder: the package ran from the cache's copy
    assert folder1 != folder2
    assert not any(Path(folder1).rglob("*.nbi")) and not any(Path(folder2).rglob("*.nbi"))


def test_an_fmu_loaded_after_another_in_one_process_also_runs_from_the_cache(fmu_dir, tmp_path):
    """A host puts each FMU's resources first on the path as it loads it: the second unit
    of a process (a master loads several) still runs its package from the cache's copy,
    so its kernels too are compiled once per build, not once per extraction."""
    fmus = [fmu_dir / "GasNetwork.fmu", fmu_dir / "LinerVaporization.fmu"]
    cache = tmp_path / "cache"
    first, folders = _run(fmus, cache)
    second, _ = _run(fmus, cache)
    assert len(first) == 2 and any("compiled (cached" in ln for ln in first), first
    assert len(second) == 2 and all("loaded from the cache" in ln for ln in second), second
    assert not any(any(Path(f).rglob("*.nbi")) for f in folders)
