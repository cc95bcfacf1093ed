"""utils.PWaveTimeStep() comes from the crate's critical time step estimate (Scene::critical_time_step)
and must give, bit for bit, what SudoDEM scripts got from the former Python formula for spheres and
disks: min r·sqrt(ρ/E) (FrictMat) and sqrt(m/Kn) (stiffness materials); scripts set
O.dt = 0.5 * utils.PWaveTimeStep(), so their time step must not change by even one bit."""
import math
import random

import pytest

import sudodem.dim2
from sudodem import O, utils, FrictMat, RolFrictMat, SuperquadricsMat


def former_pwave_time_step(O):
    """The Python formula utils.PWaveTimeStep used before the crate had one (the reference)."""
    best = float("inf")
    for b in O.bodies:
        if not b.dynamic:
            continue
        r = getattr(b.shape, "radius", None)
        m = b.material
        if r is None or m is None:
            continue
        try:
            kn = m.Kn
            if kn > 0:
                best = min(best, (b.state.mass / kn) ** 0.5)
        except AttributeError:
            if m.young > 0:
                best = min(best, r * (m.density / m.young) ** 0.5)
    return best


def random_spheres(rng, mats, n=60):
    for i in range(n):
        r = math.exp(rng.uniform(math.log(1e-4), math.log(1.0)))
        O.bodies.append(utils.sphere((3 * i, 0, 0), r, material=rng.choice(mats)))


@pytest.mark.parametrize("seed", range(8))
def test_spheres_frictmat_bit_for_bit(seed):
    rng = random.Random(seed)
    mats = [FrictMat(young=math.exp(rng.uniform(math.log(1e5), math.log(1e11))), density=rng.uniform(500, 8000))
            for _ in range(3)]
    for m in mats:
        O.materials.append(m)
    random_spheres(rng, mats)
    O.bodies[0].dynamic = False
    assert utils.PWaveTimeStep() == former_pwave_time_step(O)


@pytest.mark.parametrize("seed", range(8))
def test_spheres_stiffness_materials_bit_for_bit(seed):
    rng = random.Random(100 + seed)
    mats = [RolFrictMat(Kn=math.exp(rng.uniform(math.log(1e3), math.log(1e9))), Ks=1e5, density=rng.uniform(500, 8000)),
            FrictMat(young=math.exp(rng.uniform(math.log(1e5), math.log(1e11))), density=rng.uniform(500, 8000))]
    for m in mats:
        O.materials.append(m)
    random_spheres(rng, mats)
    assert utils.PWaveTimeStep() == former_pwave_time_step(O)


@pytest.mark.parametrize("seed", range(4))
def test_disks_bit_for_bit(seed):
    rng = random.Random(200 + seed)
    O2 = sudodem.dim2.O
    mats = [FrictMat(young=math.exp(rng.uniform(math.log(1e5), math.log(1e11))), density=rng.uniform(500, 8000)),
            RolFrictMat(Kn=math.exp(rng.uniform(math.log(1e3), math.log(1e9))), Ks=1e5, density=1000)]
    for m in mats:
        O2.materials.append(m)
    for i in range(40):
        r = math.exp(rng.uniform(math.log(1e-4), math.log(1.0)))
        O2.bodies.append(sudodem.dim2.utils.disk((3 * i, 0), r, material=rng.choice(mats)))
    assert sudodem.dim2.utils.PWaveTimeStep() == former_pwave_time_step(O2)


def test_empty_scene_and_walls_only_give_inf():
    assert utils.PWaveTimeStep() == float("inf")
    O.materials.append(FrictMat(young=1e7, density=1000))
    O.bodies.append(utils.wall(0, axis=2))
    assert utils.PWaveTimeStep() == float("inf")


def test_superellipsoid_uses_the_equivalent_radius():
    from sudodem import _superquadrics_utils as sq
    mat = SuperquadricsMat(Kn=1e6, Ks=1e5, density=2000)
    O.materials.append(mat)
    b = sq.NewSuperquadrics2(0.02, 0.01, 0.015, 0.7, 1.3, mat)
    O.bodies.append(b)
    assert utils.PWaveTimeStep() == pytest.approx(math.sqrt(b.state.mass / 1e6), rel=1e-14)
    O.reset()
    fm = FrictMat(young=2e8, density=3000)
    O.materials.append(fm)
    b = sq.NewSuperquadrics2(0.02, 0.01, 0.015, 0.7, 1.3, fm)
    O.bodies.append(b)
    req = (3 * b.state.mass / 3000 / (4 * math.pi)) ** (1 / 3)
    assert utils.PWaveTimeStep() == pytest.approx(req * math.sqrt(3000 / 2e8), rel=1e-12)


def test_bit_for_bit_where_pow_and_sqrt_differ():
    # x ** 0.5 (C pow) and sqrt(x) differ in the last bit for about 1 value in 1000: the crate
    # computes it as the former formula did, so even these give the same time step.
    rng = random.Random(7)
    cases = []
    while len(cases) < 5:
        rho, young = rng.uniform(500, 8000), math.exp(rng.uniform(math.log(1e5), math.log(1e11)))
        if (rho / young) ** 0.5 != math.sqrt(rho / young):
            cases.append((rho, young))
    for rho, young in cases:
        O.reset()
        O.materials.append(FrictMat(young=young, density=rho))
        O.bodies.append(utils.sphere((0, 0, 0), 0.25))
        assert utils.PWaveTimeStep() == former_pwave_time_step(O) == 0.25 * (rho / young) ** 0.5
        assert utils.PWaveTimeStep() != 0.25 * math.sqrt(rho / young)
