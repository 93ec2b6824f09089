"""Shared fixtures: the FMUs are built once per test session into a temporary folder."""
import pytest

from ringfmu.fmi.build import build


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory):
    dest = tmp_path_factory.mktemp("fmus")
    build(dest)
    return dest


@pytest.fixture
def terminal_sigint():
    """``preexec_fn`` for a child a test interrupts as Ctrl-C in a terminal would: SIGINT at
    its default.  A shell's background job (CI started with ``&``) inherits SIGINT ignored,
    and a child that ignores it would run on to its end."""
    import signal

    return lambda: signal.signal(signal.SIGINT, signal.SIG_DFL)
