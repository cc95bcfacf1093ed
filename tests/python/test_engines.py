"""Engines, functors and the run loop: PyRunner scheduling, labels as builtins, live changes of
engine attributes, exceptions from Python engines, background runs."""
import builtins
import re
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import run_subprocess
from sudodem import (
    O, utils, sphere, RolFrictMat, FrictMat, Vector3,
    ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner, Engine,
    Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
    Ip2_RolFrictMat_RolFrictMat_RolFrictPhys, Ip2_FrictMat_FrictMat_FrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceLaw,
)

# ------------------------------------------------------------------ PyRunner scheduling

calls = []


def counter():
    """Called by PyRunner command strings: they run in this module's namespace."""
    calls.append(O.iter)


@pytest.fixture(autouse=True)
def clear_calls():
    calls.clear()
    yield
    calls.clear()


def test_pyrunner_command_string_iter_period():
    O.dt = 1e-3
    O.engines = [ForceResetter(), PyRunner(command="counter()", iterPeriod=10), NewtonIntegrator()]
    O.run(100, True)
    # SudoDEM's PeriodicEngine: due when iter - iterLast >= iterPeriod, iterLast starting at 0
    assert calls == [10, 20, 30, 40, 50, 60, 70, 80, 90]
    assert O.engines[1].nDone == 9
    assert O.engines[1].iterLast == 90
    O.run(11, True)
    assert calls[-2:] == [100, 110]


def test_pyrunner_with_callable():
    seen = []
    O.dt = 1e-3
    O.engines = [PyRunner(command=lambda: seen.append(O.iter), iterPeriod=25)]
    O.run(100, True)
    assert seen == [25, 50, 75]


def test_pyrunner_ndo_limits_runs():
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=3, nDo=4)]
    O.run(100, True)
    assert calls == [3, 6, 9, 12]


def test_pyrunner_init_run():
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=10, initRun=True)]
    O.run(35, True)
    assert calls == [0, 10, 20, 30]


def test_pyrunner_virt_period():
    O.dt = 1.0 / 64  # exact binary arithmetic of the simulated time
    O.engines = [PyRunner(command="counter()", virtPeriod=10.0 / 64)]
    O.run(100, True)
    assert calls == [10, 20, 30, 40, 50, 60, 70, 80, 90]


def test_pyrunner_iter_period_one_runs_every_step_after_the_first():
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=1)]
    O.run(5, True)
    assert calls == [1, 2, 3, 4]


def test_pyrunner_attributes_readable():
    r = PyRunner(command="counter()", iterPeriod=7, virtPeriod=0.5, realPeriod=2.0, nDo=3, initRun=True, label="r")
    assert (r.command, r.iterPeriod, r.virtPeriod, r.realPeriod, r.nDo, r.initRun) == ("counter()", 7, 0.5, 2.0, 3, True)
    assert r.label == "r"


def test_pyrunner_iter_period_changed_through_label():
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=10, label="runner")]
    O.run(20, True)
    assert calls == [10]
    runner.iterPeriod = 2  # noqa: F821  (label -> builtin)
    O.run(10, True)  # iterations 20..29; iterLast = 10
    assert calls == [10, 20, 22, 24, 26, 28]


def test_pyrunner_command_changed_through_label():
    other = []
    builtins._other_cmd = lambda: other.append(O.iter)
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=1, label="runner")]
    O.run(3, True)
    assert calls == [1, 2]
    runner.command = "_other_cmd()"  # noqa: F821
    assert runner.command == "_other_cmd()"  # noqa: F821
    O.run(3, True)
    # The new command must be the one that runs (SudoDEM semantics)
    assert other == [3, 4, 5]
    assert calls == [1, 2]


# ------------------------------------------------------------------ labels and live engines

def _falling(damping, label="newton"):
    O.bodies.append(sphere((0, 0, 0), 1))
    O.engines = [ForceResetter(), NewtonIntegrator(damping=damping, gravity=(0, 0, -10), label=label)]
    O.dt = 1e-3


def test_engine_label_becomes_builtin():
    _falling(0.2)
    assert builtins.newton is O.engines[1]
    assert newton.damping == 0.2  # noqa: F821
    assert newton.label == "newton"  # noqa: F821


def test_damping_changed_through_label_changes_running_integrator():
    _falling(0.2)
    O.step()  # first step: v = 0, sign(a v) = 0 -> undamped
    v0 = O.bodies[0].state.vel[2]
    assert v0 == pytest.approx(-10 * 1e-3, rel=1e-12)
    O.run(100, True)
    v1 = O.bodies[0].state.vel[2]
    # Eq. (2a): accelerating along v -> a (1 - damping)
    assert v1 - v0 == pytest.approx(-10 * 1e-3 * 100 * (1 - 0.2), rel=1e-10)
    newton.damping = 0.3  # noqa: F821
    assert O.engines[1].damping == 0.3
    O.run(100, True)
    v2 = O.bodies[0].state.vel[2]
    assert v2 - v1 == pytest.approx(-10 * 1e-3 * 100 * (1 - 0.3), rel=1e-10)


def test_gravity_changed_on_engine_object():
    _falling(0.0)
    O.run(10, True)
    O.engines[1].gravity = (0, 5, 0)
    assert O.engines[1].gravity == Vector3(0, 5, 0)
    O.run(10, True)
    v = O.bodies[0].state.vel
    assert tuple(v) == pytest.approx((0, 5 * 1e-2, -10 * 1e-2), rel=1e-12)


def test_engines_read_back_are_the_same_objects():
    e = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
         InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                         [Law2_ScGeom_FrictPhys_CundallStrack()]),
         NewtonIntegrator(), PyRunner(command="counter()", iterPeriod=1)]
    O.engines = e
    back = O.engines
    assert len(back) == len(e)
    assert all(a is b for a, b in zip(back, e))
    assert all(isinstance(x, Engine) for x in back)
    assert type(back[3]) is NewtonIntegrator


def test_replaced_engine_is_detached():
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0.1)]
    old = O.engines[1]
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0.2)]
    old.damping = 0.5
    assert old.damping == 0.5
    assert O.engines[1].damping == 0.2


def test_dead_engine_is_skipped():
    O.bodies.append(sphere((0, 0, 0), 1))
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0, 0, -10), dead=True)]
    O.dt = 1e-3
    O.run(10, True)
    assert O.bodies[0].state.pos == Vector3(0, 0, 0)
    O.engines[1].dead = False
    O.run(10, True)
    assert O.bodies[0].state.vel[2] == pytest.approx(-0.1, rel=1e-12)


def test_functor_labels_become_builtins():
    bo = Bo1_Sphere_Aabb(label="bo1s")
    ig = Ig2_Wall_Sphere_ScGeom(label="ig2ws")
    ip = Ip2_RolFrictMat_RolFrictMat_RolFrictPhys(label="ip2")
    law = RollingResistanceLaw(use_rolling_resistance=False, label="rrlaw")
    O.engines = [ForceResetter(), InsertionSortCollider([bo, Bo1_Wall_Aabb()]), InteractionLoop([ig], [ip], [law]),
                 NewtonIntegrator()]
    assert builtins.bo1s is bo
    assert builtins.ig2ws is ig
    assert builtins.ip2 is ip
    assert builtins.rrlaw is law
    assert law.label == "rrlaw"


def test_material_label_becomes_builtin():
    m = FrictMat(density=1000, label="sand")
    O.materials.append(m)
    assert builtins.sand is m


def _rolling_sphere(use_rr, label=""):
    mat = RolFrictMat(Kn=1e6, Ks=1e6, frictionAngle=0.5, density=2650, etaRoll=0.5)
    O.materials.append(mat)
    O.bodies.append([utils.wall(0, axis=2, sense=1), sphere((0, 0, 0.1), 0.1)])
    b = O.bodies[1]
    b.state.vel = (1, 0, 0)
    b.state.angVel = (0, 10, 0)  # rolling without slipping
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Wall_Sphere_ScGeom()], [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                                 [RollingResistanceLaw(use_rolling_resistance=use_rr, label=label)]),
                 NewtonIntegrator(damping=0, gravity=(0, 0, -9.8))]
    O.dt = 1e-5


def test_rolling_resistance_slows_a_rolling_sphere():
    _rolling_sphere(False)
    O.run(20000, True)
    free = O.bodies[1].state.vel[0]
    O.reset()
    _rolling_sphere(True)
    O.run(20000, True)
    resisted = O.bodies[1].state.vel[0]
    assert free == pytest.approx(1.0, abs=1e-2)
    assert resisted < 0.9 * free


def test_functor_attribute_changed_through_label_changes_the_simulation():
    # reference: law created with rolling resistance on
    _rolling_sphere(True)
    O.run(20000, True)
    ref = O.bodies[1].state.vel[0]
    O.reset()
    _rolling_sphere(False, label="rrlaw")
    rrlaw.use_rolling_resistance = True  # noqa: F821  (SudoDEM: acts on the running law)
    assert rrlaw.use_rolling_resistance is True  # noqa: F821
    O.run(20000, True)
    assert O.bodies[1].state.vel[0] == pytest.approx(ref, rel=1e-9)


# ------------------------------------------------------------------ exceptions from Python engines

class MyError(Exception):
    pass


def raise_my_error():
    raise MyError("from a PyRunner")


def test_exception_in_pyrunner_string_propagates_with_its_type():
    O.dt = 1e-3
    O.engines = [ForceResetter(), PyRunner(command="raise_my_error()", iterPeriod=5), NewtonIntegrator()]
    with pytest.raises(MyError, match="from a PyRunner"):
        O.run(100, True)
    assert O.iter == 5
    assert O.running is False


def test_exception_in_pyrunner_callable_propagates_with_its_type():
    def bad():
        return {}["missing"]
    O.dt = 1e-3
    O.engines = [PyRunner(command=bad, iterPeriod=3)]
    with pytest.raises(KeyError):
        O.run(100, True)
    assert O.iter == 3


def test_run_resumes_after_pyrunner_exception():
    state = {"n": 0}

    def flaky():
        state["n"] += 1
        if state["n"] == 2:
            raise ValueError("once")
    O.bodies.append(sphere((0, 0, 0), 1))
    O.engines = [ForceResetter(), PyRunner(command=flaky, iterPeriod=10), NewtonIntegrator(damping=0, gravity=(0, 0, -1))]
    O.dt = 1e-2
    with pytest.raises(ValueError):
        O.run(100, True)
    O.run(100 - O.iter, True)
    assert O.iter == 100
    # gravity integrated in every one of the 100 steps despite the interruption
    assert O.bodies[0].state.vel[2] == pytest.approx(-1.0, rel=1e-12)


def test_exception_in_background_run_is_reraised_by_wait():
    O.dt = 1e-3
    O.engines = [PyRunner(command="raise_my_error()", iterPeriod=50)]
    O.run(1000)
    with pytest.raises(MyError):
        O.wait()
    assert O.iter == 50
    assert O.running is False
    O.wait()  # the error is reported once


# ------------------------------------------------------------------ background runs

def _free_scene():
    O.bodies.append(sphere((0, 0, 0), 1))
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0, 0, -1))]
    O.dt = 1e-6


def test_background_run_then_pause_stops_it():
    _free_scene()
    O.run()
    assert O.running is True
    time.sleep(0.1)
    i1 = O.iter
    time.sleep(0.05)
    assert O.iter > i1  # still running, and O.iter readable meanwhile
    O.pause()
    assert O.running is False
    i2 = O.iter
    time.sleep(0.1)
    assert O.iter == i2
    assert O.time == pytest.approx(i2 * 1e-6, rel=1e-9)
    # state is consistent: v = g t at the pause
    assert O.bodies[0].state.vel[2] == pytest.approx(-i2 * 1e-6, rel=1e-9)


def test_background_run_n_then_wait_reaches_exact_iter():
    _free_scene()
    O.run(123, True)
    start = O.iter
    O.run(1000)
    O.wait()
    assert O.iter == start + 1000
    assert O.running is False


def test_running_flag_and_guards_during_a_run():
    _free_scene()
    assert O.running is False
    O.run()
    try:
        assert O.running is True
        with pytest.raises(RuntimeError):
            O.run(10, True)
        with pytest.raises(RuntimeError):
            O.engines = []
    finally:
        O.pause()
    assert O.running is False
    n = O.iter
    O.step()
    assert O.iter == n + 1


def test_pyrunner_runs_in_background_run():
    O.dt = 1e-3
    O.engines = [PyRunner(command="counter()", iterPeriod=100)]
    O.run(1000)
    O.wait()
    assert calls == list(range(100, 1000, 100))


def test_reset_stops_a_background_run():
    _free_scene()
    O.run()
    time.sleep(0.02)
    O.reset()
    assert O.running is False and O.iter == 0 and len(O.bodies) == 0


# ------------------------------------------------------------------ O.pause() from a PyRunner, Ctrl-C

def test_pause_from_pyrunner_stops_a_foreground_run():
    """SudoDEM idiom: a PyRunner checks a criterion and calls O.pause()."""
    def stopper():
        if O.iter >= 50:
            O.pause()
    O.dt = 1e-3
    O.engines = [PyRunner(command=stopper, iterPeriod=1)]
    O.run(1000, True)
    assert 50 <= O.iter <= 51
    assert O.running is False


def test_pause_from_pyrunner_stops_a_background_run():
    # In a fresh process: a failure here can leave the scene stuck in the running state.
    code = textwrap.dedent("""
        import time
        from sudodem import *
        def stopper():
            if O.iter >= 50:
                O.pause()
        O.dt = 1e-3
        O.engines = [PyRunner(command=stopper, iterPeriod=1)]
        O.run()
        t0 = time.time()
        while O.running and time.time() - t0 < 3:
            time.sleep(0.01)
        print("STATE", O.running, O.iter, flush=True)
        O.wait()
        O.engines = [PyRunner(command=lambda: None, iterPeriod=1)]
        O.run(10, True)
        print("AFTER", O.running, O.iter, flush=True)
    """)
    p = run_subprocess([sys.executable, "-c", code], timeout=60, env={"RUST_BACKTRACE": "0"})
    m = re.search(r"STATE (\w+) (\d+)", p.stdout)
    assert m, (p.stdout, p.stderr[-3000:])
    assert m.group(1) == "False", f"still running after O.pause() from a PyRunner; stderr:\n{p.stderr[-3000:]}"
    assert 50 <= int(m.group(2)) <= 51
    assert "panicked" not in p.stderr and "PanicException" not in p.stderr, p.stderr[-3000:]
    assert p.returncode == 0, p.stderr[-3000:]
    m = re.search(r"AFTER (\w+) (\d+)", p.stdout)
    assert m and m.group(1) == "False" and int(m.group(2)) == int(re.search(r"STATE \w+ (\d+)", p.stdout).group(1)) + 10


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT delivery")
def test_ctrl_c_interrupts_a_foreground_run():
    code = textwrap.dedent("""
        from sudodem import *
        O.bodies.append(sphere((0,0,0),1))
        O.engines = [ForceResetter(), NewtonIntegrator()]
        O.dt = 1e-9
        print("START", flush=True)
        try:
            O.run(10**12, True)
        except KeyboardInterrupt:
            print("INTERRUPTED", O.running, O.iter > 0, flush=True)
        n = O.iter
        O.run(5, True)
        print("AFTER", O.iter - n, flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "START"
        time.sleep(0.3)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0, err
    assert "INTERRUPTED False True" in out
    assert "AFTER 5" in out


def test_reads_during_a_background_run_see_whole_steps():
    # ten identical free-falling spheres: any consistent snapshot has all z equal and
    # z = -g dt^2 n(n+1)/2 for the iteration n at which it was taken
    import numpy as np
    O.bodies.append([sphere((3 * i, 0, 0), 1) for i in range(10)])
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0, 0, -1))]
    O.dt = 1e-4
    O.run()
    try:
        t0 = time.time()
        n_reads = 0
        while time.time() - t0 < 0.3:
            z = O.bodies.positions()[:, 2]
            assert np.all(z == z[0])
            n_reads += 1
    finally:
        O.pause()
    assert n_reads > 10
    n = O.iter
    assert O.bodies[0].state.pos[2] == pytest.approx(-1e-8 * n * (n + 1) / 2, rel=1e-6)


def test_omega_constructor_gives_the_same_scene():
    from sudodem import Omega
    O.dt = 1e-3
    O.engines = [ForceResetter()]
    O.run(7, True)
    o = Omega()
    assert o.iter == 7 and o.dt == 1e-3 and o.dim == 3
    with pytest.raises(ValueError, match="dim"):
        Omega(4)
