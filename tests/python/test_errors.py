"""Bad input gives the documented Python exception, with a message naming the argument; scene
set-up errors are reported at the first step; nothing crashes the interpreter."""
import math
import re
import sys
import textwrap

import numpy as np
import pytest

from conftest import run_subprocess
from sudodem import (
    O, utils, sphere, FrictMat, RolFrictMat, Vector3,
    ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner,
    Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
    Ip2_FrictMat_FrictMat_FrictPhys, Ip2_RolFrictMat_RolFrictMat_RolFrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceLaw,
)

NAN = float("nan")
INF = float("inf")


# ------------------------------------------------------------------ constructors and setters

@pytest.mark.parametrize("r", [0.0, -1.0, NAN, INF, -INF])
def test_sphere_bad_radius(r):
    with pytest.raises(ValueError, match="radius"):
        sphere((0, 0, 0), r)
    assert len(O.bodies) == 0


def test_shape_radius_setter_rejects_bad_radius():
    O.bodies.append(sphere((0, 0, 0), 1))
    for r in (0.0, -2.0, NAN):
        with pytest.raises(ValueError, match="radius"):
            O.bodies[0].shape.radius = r
    assert O.bodies[0].shape.radius == 1.0


@pytest.mark.parametrize("cls", [FrictMat, RolFrictMat])
@pytest.mark.parametrize("rho", [0.0, -2650.0, NAN])
def test_material_bad_density(cls, rho):
    with pytest.raises(ValueError, match="density"):
        cls(density=rho)


def test_material_density_setter_rejects_and_keeps_old_value():
    m = FrictMat(density=2000)
    with pytest.raises(ValueError, match="density"):
        m.density = -1
    assert m.density == 2000
    O.materials.append(m)
    with pytest.raises(ValueError, match="density"):
        O.materials[0].density = 0
    assert O.materials[0].density == 2000


def test_material_other_ranges():
    with pytest.raises(ValueError, match="frictionAngle"):
        FrictMat(frictionAngle=-0.1)
    with pytest.raises(ValueError, match="frictionAngle"):
        FrictMat(frictionAngle=NAN)
    with pytest.raises(ValueError, match="Kn"):
        RolFrictMat(Kn=-1)
    with pytest.raises(ValueError, match="young"):
        FrictMat(young=-1)


@pytest.mark.parametrize("dt", [0, 0.0, -1, -1e-9, NAN, INF])
def test_bad_dt(dt):
    O.dt = 1e-4
    with pytest.raises(ValueError, match="dt"):
        O.dt = dt
    assert O.dt == 1e-4


@pytest.mark.parametrize("center", [(0, NAN, 0), (INF, 0, 0), np.array([0, 0, np.nan])])
def test_nan_in_center(center):
    with pytest.raises(ValueError, match="center"):
        sphere(center, 1)


def test_wrong_center_length_and_type():
    with pytest.raises(ValueError, match="center"):
        sphere((0, 0), 1)
    with pytest.raises(ValueError, match="center"):
        sphere((0, 0, 0, 0), 1)
    with pytest.raises(TypeError, match="center"):
        sphere("abc", 1)
    with pytest.raises(TypeError, match="center"):
        sphere(None, 1)


def test_nan_in_state_setters():
    O.bodies.append(sphere((0, 0, 0), 1))
    st = O.bodies[0].state
    for name in ("pos", "vel", "angVel"):
        with pytest.raises(ValueError, match=name):
            setattr(st, name, (0, NAN, 0))
    with pytest.raises(ValueError, match="mass"):
        st.mass = 0
    with pytest.raises(ValueError, match="inertia"):
        st.inertia = (1, -1, 1)
    assert st.pos == Vector3(0, 0, 0)


def test_nan_force():
    O.bodies.append(sphere((0, 0, 0), 1))
    with pytest.raises(ValueError, match="force"):
        O.forces.addF(0, (0, NAN, 0))
    with pytest.raises(IndexError):
        O.forces.addF(5, (0, 0, 0))


@pytest.mark.parametrize("axis", [3, -1, 7])
def test_wall_bad_axis(axis):
    with pytest.raises(ValueError, match="axis"):
        utils.wall(0, axis=axis)


@pytest.mark.parametrize("sense", [2, -2, 5])
def test_wall_bad_sense(sense):
    with pytest.raises(ValueError, match="sense"):
        utils.wall(0, axis=2, sense=sense)


def test_wall_nan_position():
    with pytest.raises(ValueError, match="position"):
        utils.wall(NAN, axis=0)


@pytest.mark.parametrize("dofs", ["q", "xq", "w", "xyzXYZa"])
def test_bad_blocked_dofs(dofs):
    O.bodies.append(sphere((0, 0, 0), 1))
    O.bodies[0].state.blockedDOFs = "x"
    with pytest.raises(ValueError, match="blockedDOFs"):
        O.bodies[0].state.blockedDOFs = dofs
    assert O.bodies[0].state.blockedDOFs == "x"


@pytest.mark.parametrize("d", [1.5, 1.0, -0.1, NAN])
def test_newton_bad_damping(d):
    with pytest.raises(ValueError, match="damping"):
        NewtonIntegrator(damping=d)
    n = NewtonIntegrator(damping=0.1)
    with pytest.raises(ValueError, match="damping"):
        n.damping = d
    assert n.damping == 0.1


def test_interaction_loop_wrong_functor_kinds():
    with pytest.raises(TypeError):
        InteractionLoop([Bo1_Sphere_Aabb()], [], [])
    with pytest.raises(TypeError):
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Law2_ScGeom_FrictPhys_CundallStrack()], [])
    with pytest.raises(TypeError):
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Ip2_FrictMat_FrictMat_FrictPhys()])
    with pytest.raises(TypeError):
        InteractionLoop(5, [], [])


def test_collider_wrong_functor_kind():
    with pytest.raises(TypeError, match="Bo1"):
        InsertionSortCollider([Ig2_Wall_Sphere_ScGeom()])
    with pytest.raises(TypeError):
        InsertionSortCollider([Bo1_Sphere_Aabb(), "Bo1_Wall_Aabb"])


def test_engines_must_be_engines():
    good = [ForceResetter(), NewtonIntegrator()]
    O.engines = good
    with pytest.raises(TypeError):
        O.engines = [1]
    with pytest.raises(TypeError):
        O.engines = [ForceResetter(), Bo1_Sphere_Aabb()]
    with pytest.raises(TypeError):
        O.engines = 5
    # a failed assignment leaves the engines as they were
    assert len(O.engines) == 2 and O.engines[1] is good[1]


@pytest.mark.parametrize("cls", [FrictMat, RolFrictMat])
def test_unknown_material_keyword(cls):
    with pytest.raises(TypeError, match="bogusAttr"):
        cls(density=1000, bogusAttr=3)


def test_unknown_engine_keyword():
    with pytest.raises(TypeError, match="dampnig"):
        NewtonIntegrator(dampnig=0.1)
    with pytest.raises(TypeError):
        Ig2_Sphere_Sphere_ScGeom(foo=1)


def test_pyrunner_bad_arguments():
    with pytest.raises(TypeError, match="command"):
        PyRunner(command=5)
    with pytest.raises(SyntaxError):
        PyRunner(command="f(", iterPeriod=1)
    with pytest.raises(ValueError, match="iterPeriod"):
        PyRunner(command="pass", iterPeriod=-1)
    with pytest.raises(ValueError, match="virtPeriod"):
        PyRunner(command="pass", virtPeriod=-1.0)


def test_body_of_other_dimension_rejected():
    import sudodem.dim2 as d2
    with pytest.raises(TypeError):
        O.bodies.append(d2.utils.disk((0, 0), 1))
    with pytest.raises(TypeError):
        d2.O.bodies.append(sphere((0, 0, 0), 1))


def test_bad_material_argument_of_sphere():
    with pytest.raises(ValueError, match="material"):
        sphere((0, 0, 0), 1, material=5)
    with pytest.raises(KeyError):
        sphere((0, 0, 0), 1, material="nolabel")
    with pytest.raises(TypeError):
        sphere((0, 0, 0), 1, material=2.5)


# ------------------------------------------------------------------ scene set-up errors at run time

def _two_spheres(geoms, bounds=None, physs=None, laws=None, mat=None):
    O.materials.append(mat or FrictMat(young=1e7, density=1000))
    O.bodies.append([sphere((0, 0, 0), 1), sphere((0, 0, 1.5), 1), utils.wall(-1, axis=2)])
    O.engines = [
        ForceResetter(),
        InsertionSortCollider(bounds if bounds is not None else [Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop(geoms, physs if physs is not None else [Ip2_FrictMat_FrictMat_FrictPhys()],
                        laws if laws is not None else [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(gravity=(0, 0, -9.81)),
    ]
    O.dt = 1e-5


def test_missing_sphere_sphere_geom_functor():
    _two_spheres([Ig2_Wall_Sphere_ScGeom()])
    with pytest.raises(ValueError) as ei:
        O.step()
    msg = str(ei.value)
    assert "Sphere" in msg and "Ig2_Sphere_Sphere_ScGeom" in msg
    assert O.iter == 0
    # fixing the engines makes the scene run
    _fix = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
            InteractionLoop([Ig2_Wall_Sphere_ScGeom(), Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                            [Law2_ScGeom_FrictPhys_CundallStrack()]),
            NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.engines = _fix
    O.run(10, True)
    assert O.iter == 10
    assert O.interactions.countReal() == 2


def test_missing_wall_sphere_geom_functor():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom()])
    with pytest.raises(ValueError, match="Ig2_Wall_Sphere_ScGeom"):
        O.step()


def test_missing_sphere_bound_functor():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], bounds=[Bo1_Wall_Aabb()])
    with pytest.raises(ValueError, match="Bo1_Sphere_Aabb"):
        O.step()
    assert O.iter == 0


def test_missing_wall_bound_functor():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], bounds=[Bo1_Sphere_Aabb()])
    with pytest.raises(ValueError, match="Bo1_Wall_Aabb"):
        O.step()


def test_missing_phys_functor():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                 physs=[Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()])
    with pytest.raises(ValueError, match="Ip2_FrictMat_FrictMat_FrictPhys"):
        O.step()


def test_missing_phys_functor_message_names_two_bodies():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                 physs=[Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()])
    with pytest.raises(ValueError) as ei:
        O.step()
    ids = re.findall(r"#(\d+)", str(ei.value))
    assert len(ids) == 2 and ids[0] != ids[1], str(ei.value)


def test_missing_law():
    _two_spheres([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], laws=[])
    with pytest.raises(ValueError, match="Law2"):
        O.step()


def test_missing_functor_error_in_background_run_reraised_by_wait():
    _two_spheres([Ig2_Wall_Sphere_ScGeom()])
    O.run(100)
    with pytest.raises(ValueError, match="Ig2_Sphere_Sphere_ScGeom"):
        O.wait()
    assert O.running is False


def _listing1_scene(dt):
    mat = RolFrictMat(Kn=1e8, Ks=7e7, frictionAngle=0, density=2650)
    O.materials.append(mat)
    O.bodies.append(sphere((0, 0, 1.0), 1.0, material=mat))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Wall_Sphere_ScGeom()], [Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()],
                                 [RollingResistanceLaw(use_rolling_resistance=False)]),
                 NewtonIntegrator(damping=0.1, gravity=(0., 0.0, -9.8))]
    O.dt = dt


@pytest.mark.parametrize("dt", [1e200, 1e160])
def test_blow_up_raises_runtime_error_naming_a_body(dt):
    _listing1_scene(dt)
    with pytest.raises(RuntimeError, match=r"body #0") as ei:
        O.run(100, True)
    assert "dt" in str(ei.value) or "time step" in str(ei.value)
    assert O.running is False


def test_nonfinite_orientation_is_not_silent():
    # |angVel| * dt overflows: the orientation becomes NaN; the run must not end silently
    O.bodies.append(sphere((0, 0, 0), 1))
    O.bodies[0].state.angVel = (0, 0, 1e200)
    O.engines = [ForceResetter(), NewtonIntegrator(damping=0)]
    O.dt = 1e200
    try:
        O.run(3, True)
    except RuntimeError as e:
        assert "#0" in str(e)
        return
    q = O.bodies[0].state.ori
    assert all(math.isfinite(c) for c in (q.w, q.x, q.y, q.z)), "O.run ended normally with a NaN orientation"


def test_stable_dt_does_not_raise():
    _listing1_scene(1e-4)
    O.run(1000, True)
    assert all(math.isfinite(x) for x in O.bodies[0].state.pos)


def test_no_error_crashes_the_interpreter():
    """All of the above in a fresh interpreter: it must end normally, and O must still work."""
    code = textwrap.dedent("""
        import math
        from sudodem import *
        def expect(exc, f):
            try:
                f()
            except exc:
                return
            raise SystemExit("no %s from %r" % (exc.__name__, f))
        def setdt(v): O.dt = v
        def seteng(v): O.engines = v
        expect(ValueError, lambda: sphere((0,0,0), -1))
        expect(ValueError, lambda: sphere((0,0,0), float('nan')))
        expect(ValueError, lambda: FrictMat(density=0))
        expect(ValueError, lambda: setdt(float('nan')))
        expect(ValueError, lambda: utils.wall(0, axis=3))
        expect(ValueError, lambda: utils.wall(0, axis=2, sense=2))
        expect(ValueError, lambda: NewtonIntegrator(damping=1.5))
        expect(TypeError, lambda: InteractionLoop([Bo1_Sphere_Aabb()], [], []))
        expect(TypeError, lambda: InsertionSortCollider([Ig2_Wall_Sphere_ScGeom()]))
        expect(TypeError, lambda: seteng([1]))
        expect(TypeError, lambda: FrictMat(nonsense=1))
        O.bodies.append([sphere((0,0,0),1), sphere((0,0,1.5),1)])
        O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                     InteractionLoop([Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                     [Law2_ScGeom_FrictPhys_CundallStrack()]), NewtonIntegrator()]
        O.dt = 1e-5
        expect(ValueError, O.step)
        O.engines = [ForceResetter(), InsertionSortCollider([]), NewtonIntegrator()]
        expect(ValueError, O.step)
        O.reset()
        O.bodies.append(sphere((0,0,0),1))
        O.engines = [ForceResetter(), NewtonIntegrator(gravity=(0,0,-10))]
        O.dt = 1e200
        expect(RuntimeError, lambda: O.run(10, True))
        O.engines = [PyRunner(command='1/0', iterPeriod=1)]
        O.dt = 1e-3
        expect(ZeroDivisionError, lambda: O.run(10, True))
        O.run(10)
        expect(ZeroDivisionError, O.wait)
        O.reset()
        O.bodies.append(sphere((0,0,0),1))
        O.engines = [ForceResetter(), NewtonIntegrator(damping=0, gravity=(0,0,-10))]
        O.dt = 1e-3
        O.run(100, True)
        print("ALIVE", O.iter, O.bodies[0].state.vel[2])
    """)
    p = run_subprocess([sys.executable, "-c", code], timeout=60)
    assert p.returncode == 0, (p.returncode, p.stdout, p.stderr)
    m = re.search(r"ALIVE (\d+) (\S+)", p.stdout)
    assert m and int(m.group(1)) == 100
    assert float(m.group(2)) == pytest.approx(-1.0, rel=1e-12)
