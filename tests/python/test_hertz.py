"""Hertz–Mindlin from Python: SudoDEM's/YADE's names, the MindlinPhys record, the materials with
G and nu, bad input, time-step estimates, checkpoints, and the same physics in 2D."""
import math
import re

import pytest

import sudodem
from sudodem import (O, FrictMat, SuperquadricsMat2, PolySuperellipsoidMat2, GJKParticleMat2, sphere, wall, utils,
                     ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, Bo1_Sphere_Aabb,
                     Bo1_Wall_Aabb, Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom,
                     Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
                     Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack)


def _impact_scene(E=7e10, nu=0.3, rho=2699.0, R=0.1, v=0.2, ip2=None, law=None):
    O.reset()
    O.materials.append(FrictMat(young=E, poisson=nu, density=rho, frictionAngle=0.3, label="al"))
    O.materials.append(FrictMat(young=1e30, poisson=0.0, density=rho, frictionAngle=0.3, label="rigid"))
    O.bodies.append(wall(0, axis=2, sense=1, material="rigid"))
    b = O.bodies.append(sphere((0, 0, R * 1.00001), R, material="al"))
    O.bodies[b].state.vel = (0, 0, -v)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                                 [ip2 or Ip2_FrictMat_FrictMat_MindlinPhys()], [law or Law2_ScGeom_MindlinPhys_Mindlin()]),
                 NewtonIntegrator(damping=0, gravity=(0, 0, 0))]
    O.dt = 1e-7
    return b


def test_mindlin_record_has_yade_attributes():
    E, nu, R = 7e10, 0.3, 0.1
    b = _impact_scene(E, nu, R=R)
    O.run(3000, True)  # mid-contact (tc ≈ 0.73 ms)
    i = O.interactions.withBody(b)[0]
    p, d = i.phys, i.geom.penetrationDepth
    Es = E / (1 - nu ** 2)
    G = E / (2 * (1 + nu))
    Gs = 1 / ((2 - nu) / G)
    assert p.kno == pytest.approx(4 / 3 * Es * math.sqrt(R), rel=1e-9)
    assert p.kso == pytest.approx(8 * Gs * math.sqrt(R), rel=1e-9)
    assert p.normalForce.norm() == pytest.approx(p.kno * d ** 1.5, rel=1e-9)
    assert p.kn == pytest.approx(1.5 * p.kno * math.sqrt(d), rel=1e-9)  # tangent stiffness, as YADE's
    assert p.ks == pytest.approx(p.kso * math.sqrt(d), rel=1e-9)
    assert p.radius == pytest.approx(R, rel=1e-9)
    assert list(p.usTotal) == [0, 0, 0] and p.isSliding is False
    assert isinstance(p, sudodem.MindlinPhys)


def test_restitution_from_en_and_parameters_read_back():
    ip2 = Ip2_FrictMat_FrictMat_MindlinPhys(en=0.5, es=0.5, krot=0.0, label="mindlinIp2")
    assert ip2.en == 0.5 and ip2.betan == pytest.approx(0.2330, abs=2e-4) and ip2.betas == ip2.betan
    b = _impact_scene(E=3.8e11, nu=0.23, rho=4000, R=0.0025, v=3.9, ip2=ip2)
    O.dt = 1e-8
    O.run(20000, True)
    assert O.bodies[b].state.vel[2] / 3.9 == pytest.approx(0.5, rel=0.01)


@pytest.mark.parametrize("kw, msg", [
    (dict(en=0.0), "en = 0 is out of range: must be in (0, 1]"),
    (dict(en=1.5), "en = 1.5 is out of range"),
    (dict(es=float("nan")), "es = NaN is out of range"),
    (dict(betan=1.0), "betan = 1 is out of range: must be in [0, 1)"),
    (dict(krot=-1.0), "krot = -1 is out of range: must be >= 0"),
    (dict(gamma=0.1), "gamma = 0.1 (adhesion) is not supported yet"),
])
def test_bad_mindlin_parameters(kw, msg):
    with pytest.raises(ValueError, match=re.escape(msg)):
        Ip2_FrictMat_FrictMat_MindlinPhys(**kw)


def test_unknown_keyword_and_adhesion():
    with pytest.raises(TypeError, match="unexpected keyword argument 'foo'"):
        Ip2_FrictMat_FrictMat_MindlinPhys(foo=1)
    with pytest.raises(ValueError, match="includeAdhesion=True is not supported"):
        Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=True)
    assert Law2_ScGeom_MindlinPhys_Mindlin(includeMoment=True).includeMoment is True


def test_poisson_ratio_out_of_range_is_named_at_the_first_step():
    _impact_scene(nu=0.3)
    O.materials[0].poisson = 0.7  # fine for the linear law (ks/kn), not for Hertz
    with pytest.raises(ValueError, match=r"poisson of the material of body #\d.*Ip2_FrictMat_FrictMat_MindlinPhys.*\[0, 0.5\]"):
        O.step()


def test_hertz_contacts_need_a_hertz_law():
    _impact_scene(law=Law2_ScGeom_FrictPhys_CundallStrack())
    with pytest.raises(Exception, match="Law2_ScGeom_MindlinPhys_Mindlin"):
        O.step()


def test_mixed_loop_applies_each_law_to_its_contacts():
    # Linear physics listed after Hertz: the Hertz functor is more specific for FrictMat pairs.
    b = _impact_scene(ip2=None)
    O.engines[2] = InteractionLoop([Ig2_Wall_Sphere_ScGeom()],
                                   [Ip2_FrictMat_FrictMat_FrictPhys(), Ip2_FrictMat_FrictMat_MindlinPhys()],
                                   [Law2_ScGeom_FrictPhys_CundallStrack(), Law2_ScGeom_MindlinPhys_Mindlin()])
    O.run(3000, True)
    assert O.interactions.withBody(b)[0].phys.kno > 0


def test_mat2_materials_g_and_nu():
    m = SuperquadricsMat2(G=10e9, nu=0.25, density=2650, label="q")
    assert m.G == pytest.approx(10e9) and m.nu == 0.25
    m.nu = 0.3
    assert m.G == pytest.approx(10e9)  # G kept, E follows
    d = SuperquadricsMat2()
    assert d.G == pytest.approx(29e9) and d.nu == 0.15 and d.Kn == 1e8  # SudoDEM's defaults
    assert isinstance(d, sudodem.SuperquadricsMat)
    assert isinstance(PolySuperellipsoidMat2(), sudodem.PolySuperellipsoidMat)
    assert isinstance(GJKParticleMat2(), sudodem.GJKParticleMat)
    with pytest.raises(ValueError, match="nu = 0.6 is out of range: must be in \\[0, 0.5\\]"):
        SuperquadricsMat2(nu=0.6)
    with pytest.raises(ValueError, match="G = -1"):
        SuperquadricsMat2(G=-1)
    O.reset()
    i = O.materials.append(SuperquadricsMat2(G=5e9, nu=0.2))
    assert type(O.materials[i]).__name__ == "SuperquadricsMat2" and O.materials[i].G == pytest.approx(5e9)


def test_time_step_estimates():
    R, rho, E, nu = 0.01, 2500.0, 1e9, 0.25
    O.reset()
    O.materials.append(FrictMat(young=E, poisson=nu, density=rho))
    O.bodies.append(sphere((0, 0, 0), R))
    assert utils.SpherePWaveTimeStep(R, rho, E) == pytest.approx(R * math.sqrt(rho / E))
    assert utils.PWaveTimeStep() == pytest.approx(R * math.sqrt(rho / E))
    G = E / (2 * (1 + nu))
    assert utils.RayleighWaveTimeStep() == pytest.approx(math.pi * R * math.sqrt(rho / G) / (0.1631 * nu + 0.8766))
    with pytest.raises(ValueError, match="radius = -1 is out of range"):
        utils.SpherePWaveTimeStep(-1, rho, E)
    with pytest.raises(TypeError, match="young must be a number"):
        utils.SpherePWaveTimeStep(R, rho, "x")
    # A Hertz material: the estimate uses G and nu, not Kn.
    O.reset()
    O.materials.append(SuperquadricsMat2(G=G, nu=nu, density=rho, Kn=1.0))
    O.bodies.append(sphere((0, 0, 0), R))
    assert utils.PWaveTimeStep() == pytest.approx(R * math.sqrt(rho / E))


def test_checkpoint_keeps_the_hertz_state(tmp_path):
    b = _impact_scene()
    O.run(2000, True)
    f = str(tmp_path / "h.sudodem")
    O.save(f)
    O.run(1000, True)
    ref = O.interactions.withBody(b)[0].phys.normalForce.norm()
    O.load(f)
    O.run(1000, True)
    assert O.interactions.withBody(b)[0].phys.normalForce.norm() == ref


def test_energy_of_hertz_contacts():
    b = _impact_scene()
    O.trackEnergy = True
    O.run(3000, True)
    i = O.interactions.withBody(b)[0]
    fn, d = i.phys.normalForce.norm(), i.geom.penetrationDepth
    assert O.energy["elastPotential"] == pytest.approx(0.4 * fn * d, rel=1e-9)


def test_disks_in_2d():
    from sudodem import dim2
    O2 = dim2.O
    O2.reset()
    O2.materials.append(dim2.FrictMat(young=7e10, poisson=0.3, density=2699, frictionAngle=0))
    O2.materials.append(dim2.FrictMat(young=1e30, poisson=0, density=2699, frictionAngle=0))
    O2.bodies.append(dim2.wall(0, axis=1, sense=1, material=1))
    b = O2.bodies.append(dim2.disk((0, 0.1 * 1.00001), 0.1, material=0))
    O2.bodies[b].state.vel = (0, -0.2)
    O2.engines = [dim2.ForceResetter(), dim2.InsertionSortCollider([dim2.Bo1_Disk_Aabb(), dim2.Bo1_Wall_Aabb()]),
                  dim2.InteractionLoop([dim2.Ig2_Wall_Disk_ScGeom()], [dim2.Ip2_FrictMat_FrictMat_MindlinPhys(en=0.7)],
                                       [dim2.Law2_ScGeom_MindlinPhys_Mindlin()]),
                  dim2.NewtonIntegrator(damping=0, gravity=(0, 0))]
    O2.dt = 1e-7
    O2.run(20000, True)
    assert O2.bodies[b].state.vel[1] / 0.2 == pytest.approx(0.7, rel=0.01)
