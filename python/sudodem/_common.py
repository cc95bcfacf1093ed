"""Helpers shared by the 3D and 2D ``utils`` modules."""
import random as _random

from ._core import Material, FrictMat


def defaultMaterial():
    """SudoDEM's default material: ``FrictMat(density=1e3, young=1e7, poisson=.3, frictionAngle=.5)``."""
    return FrictMat(density=1e3, young=1e7, poisson=0.3, frictionAngle=0.5, label="defaultMat")


def resolve_material(O, material):
    """A ``material=`` argument as SudoDEM takes it: a Material, an id in ``O.materials``
    (-1: the last one, the default material if there is none), a label, or a callable."""
    if isinstance(material, Material):
        return material
    if callable(material):
        m = material()
        if not isinstance(material, Material) and not isinstance(m, Material):
            raise TypeError("material: the callable must return a Material")
        return m
    if isinstance(material, str):
        return O.materials[material]
    if isinstance(material, int):
        if len(O.materials) == 0:
            if material != -1:
                raise ValueError(f"material = {material} is out of range: O.materials is empty (use -1 for the default material)")
            O.materials.append(defaultMaterial())
        n = len(O.materials)
        if not -n <= material < n:
            raise ValueError(f"material = {material} is out of range: must be in [-{n}, {n - 1}] (ids of O.materials)")
        return O.materials[material]
    raise TypeError(f"material must be a Material, an int id, a label or a callable, got {type(material).__name__}")


def randomColor():
    """A random RGB colour."""
    return (_random.random(), _random.random(), _random.random())


def PWaveTimeStep(O):
    """Critical time step estimate of the scene (the crate's ``Scene::critical_time_step``): the
    smallest over the dynamic bodies, each with its own material, of r·sqrt(ρ/E) for a material
    given by Young's modulus (FrictMat; r the radius of a sphere or disk, the equivalent radius
    of the other shapes) and sqrt(m/Kn) for a material with explicit stiffness Kn; inf when no
    body has an estimate. ``O.dt = 0.5 * PWaveTimeStep()`` is the usual setting."""
    from . import _core
    r = _core._critical_time_step(O.dim)
    return float("inf") if r is None else r[0]


def RayleighWaveTimeStep(O):
    """Rayleigh-wave time step estimate of the scene (for Hertz–Mindlin contacts): the smallest
    over the dynamic bodies of π r sqrt(ρ/G) / (0.1631 ν + 0.8766), with G = E/(2(1+ν)) from the
    body material's ``young`` and ``poisson`` (``G`` and ``nu`` of the ``...Mat2`` materials) and r
    the radius (equivalent radius of non-spherical shapes); inf when no body has a Young's
    modulus material. A fraction of it (e.g. 0.2–0.3) is the usual Hertzian time step."""
    from . import _core
    r = _core._rayleigh_time_step(O.dim)
    return float("inf") if r is None else r[0]


def SpherePWaveTimeStep(radius, density, young):
    """P-wave time step of a sphere: ``radius * sqrt(density / young)``."""
    import math
    vals = {}
    for name, v in (("radius", radius), ("density", density), ("young", young)):
        if isinstance(v, bool):
            raise TypeError(f"{name} must be a number, got bool")
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise TypeError(f"{name} must be a number, got {type(v).__name__}") from None
        if not (math.isfinite(x) and x > 0):
            raise ValueError(f"{name} = {v} is out of range: must be a finite number > 0")
        vals[name] = x
    return vals["radius"] * math.sqrt(vals["density"] / vals["young"])


def setContactFriction(O, angleRad):
    """SudoDEM/YADE's ``utils.setContactFriction(angleRad)``: set ``frictionAngle`` of the
    materials of dynamic bodies to ``angleRad`` and give every existing contact the friction
    tan(min of its two materials' angles), as a new contact would get (materials used only by
    non-dynamic bodies, e.g. walls, keep theirs)."""
    import math
    a = float(angleRad)
    if not (math.isfinite(a) and 0.0 <= a < math.pi / 2):
        raise ValueError(f"angleRad = {angleRad} is out of range: must be in [0, pi/2) radians")
    for b in O.bodies:
        if b.dynamic and b.material is not None:
            b.material.frictionAngle = a
    for i in O.interactions:
        m1 = O.bodies[i.id1].material
        m2 = O.bodies[i.id2].material
        i.phys.tangensOfFrictionAngle = math.tan(min(m1.frictionAngle, m2.frictionAngle))


def calm(O, mask=-1):
    """SudoDEM/YADE's ``utils.calm(mask=-1)``: zero the velocity and angular velocity of every
    body whose ``mask`` shares a bit with ``mask``."""
    for b in O.bodies:
        if b.mask & mask:
            st = b.state
            st.vel = [0.0] * len(st.vel)
            st.angVel = 0.0 if isinstance(st.angVel, float) else [0.0, 0.0, 0.0]
