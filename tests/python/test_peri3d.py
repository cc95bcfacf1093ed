"""Peri3dController: strain paths to round-off (the cell is exp of the accumulated rate of
deformation), YADE's path convention, an elastic simple-cubic lattice under mixed control against
its analytic stress, a frictional packing held at a lateral stress while strained axially, the
end of the path (doneHook / dead), and bad input."""
import builtins
import math

import numpy as np
import pytest

import sudodem
from sudodem import O, utils, sphere
from sudodem.minieigen import Vector6

from test_periodic import _peri_spheres   # n polydisperse spheres at random in a periodic cell


def _np(m):
    return np.array([[m[i, j] for j in range(3)] for i in range(3)])


def _expm_sym(a):
    w, v = np.linalg.eigh(a)
    return v @ np.diag(np.exp(w)) @ v.T


def _engines(ctrl, before_newton=True):
    e = [sudodem.ForceResetter(), sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb()]),
         sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom()], [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()])]
    n = sudodem.NewtonIntegrator(damping=0.3)
    return e + ([ctrl, n] if before_newton else [n, ctrl])


def _gas():
    O.reset()
    O.periodic = True
    O.cell.setBox(1, 1, 1)
    mat = O.materials.append(sudodem.FrictMat(young=1e6, density=1000))
    for p in [(0.2, 0.3, 0.4), (0.7, 0.6, 0.3), (0.4, 0.8, 0.8)]:
        O.bodies.append(sphere(p, 0.05, material=mat))


def test_strain_path_is_reached_exactly_and_the_cell_is_its_exponential():
    _gas()
    goal = (0.02, -0.01, 0.005, 0.01, -0.004, 0.006)
    calls = []
    builtins._p3_done = lambda: calls.append((O.iter, list(ctrl.strain)))
    ctrl = sudodem.Peri3dController(goal=goal, stressMask=0, nSteps=100, doneHook="_p3_done()")
    O.engines = _engines(ctrl)
    O.dt = 1e-3
    O.run(101, True)
    assert len(calls) == 1 and calls[0][0] == 100          # the 101st step finds the path done
    assert list(ctrl.strain) == pytest.approx(list(goal), abs=1e-15)
    assert ctrl.progress == 1.0 and not ctrl.dead
    # constant symmetric velGrad: trsf = exp(E) with E the strain tensor (engineering shears halved)
    e = np.array([[goal[0], goal[5] / 2, goal[4] / 2], [goal[5] / 2, goal[1], goal[3] / 2],
                  [goal[4] / 2, goal[3] / 2, goal[2]]])
    assert _np(O.cell.trsf) == pytest.approx(_expm_sym(e), abs=1e-13)
    assert _np(O.cell.velGrad) == pytest.approx(np.zeros((3, 3)), abs=0)   # the cell stopped
    h = _np(O.cell.hSize)
    O.run(20, True)
    assert _np(O.cell.hSize) == pytest.approx(h, abs=0) and len(calls) == 1


def test_path_couples_follow_yade_convention_and_no_hook_means_dead():
    _gas()
    # YADE's example: goal 300, path ((2,3),(4,1),(5,2)) over 1000 steps is 450 at step 400,
    # 150 at step 800 and 300 at the end; here with a strain of 0.03 for the goal
    ctrl = sudodem.Peri3dController(goal=(0.03, 0, 0, 0, 0, 0), nSteps=1000, xxPath=[(2, 3), (4, 1), (5, 2)])
    assert [tuple(v) for v in ctrl.xxPath] == [(2, 3), (4, 1), (5, 2)]
    assert [tuple(v) for v in ctrl.yyPath] == [(1, 1)]
    O.engines = _engines(ctrl)
    O.dt = 1e-4
    O.run(200, True)
    assert ctrl.strain[0] == pytest.approx(0.0225, abs=1e-14)   # half-way to 0.045
    O.run(200, True)
    assert ctrl.strain[0] == pytest.approx(0.045, abs=1e-14)
    O.run(400, True)
    assert ctrl.strain[0] == pytest.approx(0.015, abs=1e-14)
    O.run(200, True)
    assert ctrl.strain[0] == pytest.approx(0.03, abs=1e-14)
    assert not ctrl.dead
    O.run(1, True)
    assert ctrl.dead, "without a doneHook the engine is set dead at the end of its path"
    assert math.log(O.cell.trsf[0, 0]) == pytest.approx(0.03, abs=1e-13)


def _cubic_lattice(n, a, overlap, young):
    O.reset()
    O.periodic = True
    O.cell.setBox(n * a, n * a, n * a)
    mat = O.materials.append(sudodem.FrictMat(young=young, poisson=0.5, frictionAngle=0.5, density=2600))
    r = 0.5 * a * (1 + overlap)
    for i in range(n):
        for j in range(n):
            for k in range(n):
                O.bodies.append(sphere(((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r, material=mat))
    return r


def test_elastic_cubic_lattice_under_mixed_control_gives_the_analytic_stress():
    # simple-cubic lattice, spacing a, linear law kn = E r: uniaxial strain ε along x gives
    # σxx = kn·δ/a² with δ = a·ε (the affine solution is exact for this lattice)
    a, young = 1e-2, 1e7
    r = _cubic_lattice(3, a, 1e-6, young)
    kn = young * r
    s0 = -kn * (2 * r - a) / a ** 2            # the initial (tiny) stress of every axis
    goal = -1e4
    seen = []
    builtins._lat_done = lambda: seen.append((list(ctrl.stress), list(ctrl.strain), utils.getStress(O.cell.volume)))
    ctrl = sudodem.Peri3dController(goal=(goal, 0, 0, 0, 0, 0), stressMask=0b000001, nSteps=400,
                                    doneHook="_lat_done()")
    O.engines = _engines(ctrl)
    O.dt = 1e-5
    O.run(401, True)
    assert seen
    stress, strain, s = seen[0]
    # tracking the ramp: the stress lags its ideal value by mod/(1 - mod) of one step's increment
    assert stress[0] == pytest.approx(goal, rel=2e-3)
    assert strain[1:] == pytest.approx([0.0] * 5, abs=1e-15)
    # analytic: the overlap of an x contact is (2r - a·e^ε), σxx = -kn·overlap·(a e^ε)/(a e^ε·a·a);
    # the lateral contacts keep their overlap, their stress grows as the cell's volume shrinks
    ax = a * math.exp(strain[0])
    assert stress[1] == pytest.approx(s0 * a / ax, rel=1e-9) and stress[2] == pytest.approx(s0 * a / ax, rel=1e-9)
    assert max(abs(x) for x in stress[3:]) < 1e-9 * abs(goal)
    assert stress[0] == pytest.approx(-kn * (2 * r - ax) / (a * a), rel=1e-9)
    # the controller's stress is the Love–Weber stress of the cell
    assert [s[0, 0], s[1, 1], s[2, 2], s[1, 2], s[2, 0], s[0, 1]] == pytest.approx(stress, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("before_newton", [True, False])
def test_frictional_packing_holds_its_lateral_stress_while_strained_axially(before_newton):
    _peri_spheres(250, 0.45, seed=3, mu=0.3)
    done = []
    builtins._iso3 = lambda: done.append(O.iter)
    iso = sudodem.PeriIsoCompressor(stresses=[-1e5], maxUnbalanced=1e-2, maxStrainRate=20, doneHook="_iso3()")
    O.engines = _engines(iso)
    O.dt = 1.2e-6
    for _ in range(60):
        O.run(1000, True)
        if done:
            break
    assert done
    trace = []
    builtins._p3_end = lambda: trace.append("end")
    ctrl = sudodem.Peri3dController(goal=(-0.01, -1e5, -1e5, 0, 0, 0), stressMask=0b111110, nSteps=8000,
                                    yyPath=[(0, 1), (1, 1)], zzPath=[(0, 1), (1, 1)], doneHook="_p3_end()")
    # after the integrator (SudoDEM's order) the controller corrects for the strain its stress
    # measurement has not seen yet
    O.engines = _engines(ctrl, before_newton)
    rec = []
    for _ in range(16):
        O.run(500, True)
        rec.append(list(ctrl.stress))
    O.run(1, True)
    assert trace == ["end"]
    assert ctrl.strain[0] == pytest.approx(-0.01, abs=1e-14)
    rec = np.array(rec)
    # the lateral stresses stay at the goal within 1 % (measured: 0.15 %); shear stresses are held
    # at zero within 1 % of the confinement (measured: < 60 Pa), while the axial stress rises
    assert np.all(np.abs(rec[:, 1:3] / -1e5 - 1) < 0.01), rec[:, 1:3]
    assert np.all(np.abs(rec[:, 3:]) < 1e3), rec[:, 3:]
    assert rec[-1, 0] < 1.3 * rec[0, 0] < 0
    s = utils.getStress(O.cell.volume)
    assert abs(s[1, 1] / -1e5 - 1) < 0.01 and abs(s[2, 2] / -1e5 - 1) < 0.01


def test_peri3d_bad_input_and_2d():
    with pytest.raises(ValueError, match="stressMask"):
        sudodem.Peri3dController(stressMask=64)
    with pytest.raises(ValueError, match="mod"):
        sudodem.Peri3dController(mod=1.0)
    with pytest.raises(ValueError, match="nSteps"):
        sudodem.Peri3dController(nSteps=0)
    with pytest.raises(ValueError, match="xxPath"):
        sudodem.Peri3dController(xxPath=[(2, 1), (1, 1)])
    with pytest.raises(ValueError, match="yzPath"):
        sudodem.Peri3dController(yzPath=[(1, 0)])
    with pytest.raises(TypeError, match="zzPath"):
        sudodem.Peri3dController(zzPath=3)
    with pytest.raises(ValueError, match="poissonEstimation"):
        sudodem.Peri3dController(poissonEstimation=0.5)
    with pytest.raises(ValueError, match="goal"):
        sudodem.Peri3dController(goal=(1, 2, 3))
    c = sudodem.Peri3dController(goal=Vector6(1, 2, 3, 4, 5, 6), stressMask=0b101)
    assert list(c.stressGoal) == [1, 0, 3, 0, 0, 0] and list(c.strainGoal) == [0, 2, 0, 4, 5, 6]
    assert c.lenPs == 2 and c.lenPe == 4 and list(c.ps)[:2] == [0, 2]
    O.reset()
    O.bodies.append(sphere((0, 0, 0), 0.1))
    O.engines = [sudodem.ForceResetter(), sudodem.Peri3dController()]
    O.dt = 1e-6
    with pytest.raises(Exception, match="O.periodic = True"):
        O.run(1, True)
    assert not hasattr(sudodem.dim2, "Peri3dController") or "Not yet" in (sudodem.dim2.Peri3dController.__doc__ or "")


def test_elastic_cubic_lattice_under_shear_stress_gives_the_analytic_strain():
    # pure shear γ_yz of the simple-cubic lattice (no particle spin by symmetry): each y and z
    # contact shears by a·γ/2, τ = ks·γ/(2a) with ks = ν·kn (FrictMat's poisson is ks/kn)
    a, young = 1e-2, 1e7
    # (a small initial overlap δ0: the normal forces' rotation softens the lattice by ~4·δ0/a)
    r = _cubic_lattice(3, a, 1e-5, young)
    ks = 0.5 * young * r
    tau = 10.0                                   # below the Coulomb limit μ·kn·δ0 per contact
    seen = []
    builtins._sh_done = lambda: seen.append((list(ctrl.stress), list(ctrl.strain)))
    ctrl = sudodem.Peri3dController(goal=(0, 0, 0, tau, 0, 0), stressMask=0b001000, nSteps=400,
                                    doneHook="_sh_done()")
    O.engines = _engines(ctrl)
    O.dt = 1e-5
    O.run(401, True)
    stress, strain = seen[0]
    assert stress[3] == pytest.approx(tau, rel=2e-3)
    assert strain[3] == pytest.approx(2 * a * stress[3] / ks, rel=2e-4)
    assert max(abs(w) for b in O.bodies for w in b.state.angVel) < 1e-9
    assert [strain[i] for i in (0, 1, 2, 4, 5)] == [0.0] * 5


def test_energy_balance_of_a_deforming_cell():
    # an elastic lattice compressed by a constant velGrad without damping moves affinely: the
    # elastic energy stored is the work of the cell (velGradWork is minus it), the kinetic energy
    # of the fluctuations stays zero; the explicit (left-point) work sum is O(1/steps) off
    a, young = 1e-2, 1e7
    r = _cubic_lattice(3, a, 1e-6, young)
    O.engines = _engines(sudodem.PyRunner(command="pass", iterPeriod=1000))
    O.engines[-1].damping = 0.0
    O.trackEnergy = True
    O.dt = 1e-5
    rate = -2.0                        # 2e-3 strain over 1000 steps
    O.cell.velGrad = sudodem.Matrix3(rate, 0, 0, 0, rate / 2, 0, 0, 0, 0)
    n = 1000
    O.run(n, True)
    e = dict(O.energy.items())
    assert "velGradWork" in e and e["velGradWork"] < 0
    kn = young * r
    # overlaps of the x, y and z contacts (27 spheres, one contact per axis) when the forces were
    # last computed: at the start of the last step, after n - 1 steps of deformation
    ex, ey = math.exp(rate * (n - 1) * O.dt), math.exp(rate / 2 * (n - 1) * O.dt)
    el = 27 * sum(0.5 * kn * (2 * r - a * f) ** 2 for f in (ex, ey, 1.0))
    assert e["elastPotential"] == pytest.approx(el, rel=1e-9)
    assert e["kinTrans"] < 1e-12 * el and utils.kineticEnergy() < 1e-12 * el
    assert -e["velGradWork"] == pytest.approx(el, rel=1.5 / n)


def test_energy_balance_with_a_floor_wall_in_a_deforming_cell():
    # the lattice resting on a floor (a wall does not follow the cell) is squeezed towards it:
    # the work of the cell includes the wall contacts' (the bodies move with the mean field, the
    # wall does not); elastic + velGradWork stays zero. The bodies' degrees of freedom are
    # blocked: without fluctuations they follow the cell exactly and stay pressed on the floor.
    a, young = 1e-2, 1e7
    r = _cubic_lattice(3, a, 1e-6, young)
    for b in O.bodies:
        b.state.blockedDOFs = "xyzXYZ"
    O.bodies.append(utils.wall(0.5 * a - r * (1 - 1e-6), axis=2, sense=1))
    O.engines = [sudodem.ForceResetter(),
                 sudodem.InsertionSortCollider([sudodem.Bo1_Sphere_Aabb(), sudodem.Bo1_Wall_Aabb()]),
                 sudodem.InteractionLoop([sudodem.Ig2_Sphere_Sphere_ScGeom(), sudodem.Ig2_Wall_Sphere_ScGeom()],
                                         [sudodem.Ip2_FrictMat_FrictMat_FrictPhys()],
                                         [sudodem.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 sudodem.NewtonIntegrator(damping=0.0)]
    O.trackEnergy = True
    O.dt = 1e-5
    O.cell.velGrad = sudodem.Matrix3(0, 0, 0, 0, 0, 0, 0, 0, -2.0)
    n = 1000
    O.run(n, True)
    e = dict(O.energy.items())
    walls = [i for i in O.interactions if i.isReal and (i.id1 == 27 or i.id2 == 27)]
    assert len(walls) == 9 and all(i.geom.penetrationDepth > 0.9 * 0.01 * a / 2 for i in walls)
    assert e["elastPotential"] > 0 and e["kinTrans"] == 0.0
    # (the wall's share of the stored energy: 9 contacts squeezed by z0·(1 − e^{-0.02}) vs 27
    # sphere contacts by a·(1 − e^{-0.02}): without the wall term the balance would be 8 % off)
    assert -e["velGradWork"] == pytest.approx(e["elastPotential"], rel=1.5 / n)


def test_energy_total_is_constant_in_a_sheared_frictional_packing():
    _peri_spheres(200, 0.62, seed=5, mu=math.tan(0.4))
    O.engines = _engines(sudodem.PyRunner(command="pass", iterPeriod=1000))
    O.dt = 1e-6
    O.run(3000, True)              # the overlapping random packing relaxes (damped) first
    O.trackEnergy = True
    def total():
        return sum(v for _, v in O.energy.items())
    t0 = total()
    O.cell.velGrad = sudodem.Matrix3(0, 20, 0, 0, 0, 0, 0, 0, -5)     # shear xy with compression z
    O.run(4000, True)
    e = dict(O.energy.items())
    work = -e["velGradWork"]
    assert work > 0 and e["plastDissip"] > 0 and e["nonviscDamp"] > 0
    # kinetic + elastic + dissipated + velGradWork stays constant: measured 4e-4 of the work
    assert abs(total() - t0) < 2e-3 * work, e
