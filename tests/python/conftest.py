"""Shared fixtures of the sudodem Python test suite.

``O`` is a process-wide singleton (one 3D and one 2D scene per process): every test starts and
ends with both scenes reset, and the builtins that engine/functor/material labels create are
removed again so that tests do not see each other's labels.
"""
import builtins
import os
import subprocess
import sys
from pathlib import Path

import pytest

import sudodem
import sudodem.dim2

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
BIN = Path(sys.executable).parent


def script_path(name):
    """Path of a console script (``sudodem``, ``sudodem2d``) installed next to the interpreter."""
    p = BIN / name
    if not p.exists():
        pytest.skip(f"console script {name} not found next to {sys.executable}")
    return str(p)


def run_subprocess(args, timeout=120, cwd=None, env=None):
    """Run a command, return the CompletedProcess (text mode, both streams captured)."""
    e = dict(os.environ)
    if env:
        e.update(env)
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=e)


def _reset_all():
    for o in (sudodem.O, sudodem.dim2.O):
        o.reset()


@pytest.fixture(autouse=True)
def fresh_scene():
    """Reset both scenes before and after each test; drop builtins created by labels."""
    before = set(vars(builtins))
    _reset_all()
    yield
    try:
        _reset_all()
    finally:
        for k in set(vars(builtins)) - before:
            delattr(builtins, k)


@pytest.fixture
def O():
    return sudodem.O


@pytest.fixture
def O2():
    return sudodem.dim2.O
