"""Capsules from Python: constructor, mass, bad input, and a capsule resting on a wall."""
import math

import pytest

from sudodem import *  # noqa: F401,F403
from sudodem import utils


def _scene():
    O.reset()
    m = O.materials.append(GJKParticleMat(Kn=1e4, Ks=7e3, frictionAngle=0.5, density=1000, betan=0.5))
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=m))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Capsule_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([Ig2_Wall_GJKParticle_GJKParticleGeom(), Ig2_GJKParticle_GJKParticle_GJKParticleGeom()],
                        [Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys()], [GJKParticleLaw()]),
        NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.3),
    ]
    O.dt = 1e-5
    return m


def test_capsule_mass_and_view():
    m = _scene()
    r, h = 0.01, 0.02
    b = utils.capsule((0, 0, 0.1), r, h, material=m)
    assert isinstance(b.shape, Capsule)
    assert b.shape.radius == r and b.shape.halfLength == h
    assert b.state.mass == pytest.approx(1000 * (math.pi * r * r * 2 * h + 4 / 3 * math.pi * r ** 3), rel=1e-14)


@pytest.mark.parametrize("kw", [dict(radius=0.0), dict(radius=-1.0), dict(halfLength=-0.1), dict(radius=float("nan"))])
def test_capsule_bad_input_names_the_argument(kw):
    m = _scene()
    args = dict(center=(0, 0, 0), radius=0.01, halfLength=0.02, material=m)
    args.update(kw)
    name = next(iter(kw))
    with pytest.raises(ValueError, match=name):
        utils.capsule(**args)


def test_capsule_lying_on_a_wall_settles_flat_at_its_radius():
    """A capsule dropped lying flat comes to rest on its side: axis horizontal, centre at
    z = r - mg/Kn (one contact whose point the pressure centre puts under the middle)."""
    m = _scene()
    r, h = 0.01, 0.03
    q = Quaternion((1, 0, 0), math.pi / 2)  # axis along -y
    b = O.bodies[O.bodies.append(utils.capsule((0, 0, 0.0105), r, h, orientation=q, material=m))]
    O.run(40000, True)
    mg = b.state.mass * 9.81
    assert b.state.pos[2] == pytest.approx(r - mg / 1e4, abs=2e-7)
    assert abs(b.shape.axis[2]) < 1e-6
    assert b.state.angVel.norm() < 1e-6
