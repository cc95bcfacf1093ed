"""O.run(n, wait=True) draws a progress bar (steps/s, ETA) on a terminal and stays quiet when not a
terminal or with quiet=True; a time step above the stability estimate is warned about through
logging."""
import logging
import os
import pty
import subprocess
import sys

import pytest

import sudodem

from sudodem import O, utils

SCRIPT = r"""
import sudodem
from sudodem import *
O.materials.append(FrictMat(young=1e7, density=2650))
for i in range(400):
    O.bodies.append(utils.sphere((0.02 * (i % 20), 0.02 * (i // 20), 0.1), 0.009))
O.bodies.append(utils.wall(0, axis=2, sense=1))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()]),
             NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81))]
O.dt = 1e-5
import time
n = 2000
while True:  # size the run to last ~3 s on this machine (the bar appears after 1 s)
    t0 = time.time()
    O.run(n, True, quiet=True)
    el = time.time() - t0
    if el > 0.3:
        break
    n *= 2
steps = int(n * 3.0 / el)
O.run(steps, True, quiet=QUIET)
print("done", O.iter)
"""


def run_in_pty(quiet):
    master, slave = pty.openpty()
    code = SCRIPT.replace("QUIET", "True" if quiet else "False")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=slave, close_fds=True)
    os.close(slave)
    out = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            break
        if not chunk:
            break
        out += chunk
    p.wait(timeout=120)
    os.close(master)
    assert b"done" in p.stdout.read()
    return out.decode(errors="replace")


def test_progress_bar_on_a_terminal():
    err = run_in_pty(quiet=False)
    assert "steps/s" in err and "ETA" in err and "100.0%" in err, err[-500:]


def test_quiet_on_request_and_without_terminal():
    assert "steps/s" not in run_in_pty(quiet=True)
    code = SCRIPT.replace("QUIET", "False")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=120)
    assert b"done" in r.stdout and b"steps/s" not in r.stderr


def test_time_step_above_the_stability_estimate_is_logged(caplog):
    m = sudodem_mat = None
    from sudodem import FrictMat
    O.materials.append(FrictMat(young=1e9, density=2650))
    b = utils.sphere((0, 0, 0), 0.001)
    O.bodies.append(b)
    crit = (b.state.mass / (1e9 * 0.001)) ** 0.5
    O.dt = 3 * crit
    with caplog.at_level(logging.WARNING, logger="sudodem"):
        O.run(1, True)
    assert "stability estimate" in caplog.text
    caplog.clear()
    O.dt = 0.3 * crit
    with caplog.at_level(logging.WARNING, logger="sudodem"):
        O.run(1, True)
    assert "stability estimate" not in caplog.text


def test_body_through_a_one_sided_wall_is_logged(caplog):
    from sudodem import FrictMat, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator
    from sudodem import Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys
    from sudodem import Law2_ScGeom_FrictPhys_CundallStrack
    O.materials.append(FrictMat(young=1e5, density=2650))
    O.bodies.append(utils.wall(0, axis=2, sense=1))
    fast = utils.sphere((0, 0, 0.02), 0.01)
    fast.state.vel = (0, 0, -50.0)  # far too fast for the soft contact: it tunnels through the floor
    O.bodies.append(fast)
    O.bodies.append(utils.sphere((0.3, 0, 0.02), 0.01))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Wall_Sphere_ScGeom(), sudodem.Ig2_Sphere_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, -9.81))]
    O.dt = 1e-4
    with caplog.at_level(logging.WARNING, logger="sudodem"):
        O.run(200, True)
    assert "1 dynamic body went through a one-sided wall" in caplog.text and "#1" in caplog.text
    assert O.bodies[1].state.pos[2] < -0.01 and O.bodies[2].state.pos[2] > 0
