"""Auxiliary functions of the 2D namespace: ``disk``, ``wall``, global measures."""
from .. import _core
from .._common import defaultMaterial, randomColor, resolve_material
from .. import _args as _a
from .._missing import placeholder as _placeholder

__all__ = ["fwall", "disk", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial", "randomColor", "setContactFriction",
           "calm", "PWaveTimeStep", "RayleighWaveTimeStep", "SpherePWaveTimeStep", "getStress2D", "getVoidRatio2D", "getParticleVolume2D", "getFabricTensorCN2D",
           "getFabricTensorPO2D", "getMeanCN", "avgNumInteractions", "changeParticleSize2D", "growParticles"]


def _O():
    from . import O
    return O


def disk(center, radius, z_dim=1.0, dynamic=None, fixed=False, wire=False, color=None, highlight=False, material=-1, mask=1):
    """A disk body at ``center`` of ``radius``; mass = density·area·z_dim."""
    mat = resolve_material(_O(), material)
    b = _core._disk(center, _a.real("radius", radius), mat, _a.real("z_dim", z_dim), _a.optional_boolean("dynamic", dynamic),
                    _a.boolean("fixed", fixed), _a.mask(mask), _a.color(color))
    b.shape.wire, b.shape.highlight = _a.boolean("wire", wire), _a.boolean("highlight", highlight)
    return b


def wall(position, axis, sense=0, color=None, material=-1, mask=1):
    """An infinite axis-aligned line ``x[axis] = position`` (axis 0 or 1), always fixed."""
    mat = resolve_material(_O(), material)
    return _core._wall(position, _a.integer("axis", axis, 0, 1), _a.integer("sense", sense, -1, 1), mat, 2,
                       _a.mask(mask), _a.color(color))


def fwall(vertex1, vertex2, dynamic=None, fixed=True, color=None, material=-1, mask=1, wire=False, highlight=False):
    """SudoDEM2D's finite wall: the segment from ``vertex1`` to ``vertex2`` (fixed), interacting on
    both sides; ``b.shape.normal`` is ``vertex2 - vertex1`` turned by +90°."""
    mat = resolve_material(_O(), material)
    b = _core._fwall(vertex1, vertex2, mat, _a.optional_boolean("dynamic", dynamic), _a.boolean("fixed", fixed),
                     _a.mask(mask), _a.color(color))
    b.shape.wire, b.shape.highlight = _a.boolean("wire", wire), _a.boolean("highlight", highlight)
    return b


def unbalancedForce(useMaxForce=False):
    """Unbalanced force ratio of the 2D scene."""
    return _core._unbalanced_force(2)


def kineticEnergy(findMaxId=False):
    """Total kinetic energy of the 2D scene."""
    return _core._kinetic_energy(2)


def setContactFriction(angleRad):
    """Set the friction angle of the dynamic bodies' materials and of the existing contacts."""
    from .._common import setContactFriction as _f
    _f(_O(), angleRad)


def calm(mask=-1):
    """Zero the velocities and angular velocities of the bodies whose mask shares a bit with ``mask``."""
    from .._common import calm as _f
    _f(_O(), mask)


def PWaveTimeStep():
    """Estimate of the critical time step of the 2D scene (see :func:`sudodem.utils.PWaveTimeStep`)."""
    from .._common import PWaveTimeStep as _p
    return _p(_O())


def RayleighWaveTimeStep():
    """Rayleigh-wave time step estimate of the 2D scene (Hertz–Mindlin contacts; see
    :func:`sudodem._common.RayleighWaveTimeStep`)."""
    from .._common import RayleighWaveTimeStep as _r
    return _r(_O())


def SpherePWaveTimeStep(radius, density, young):
    """P-wave time step ``radius * sqrt(density / young)`` of a sphere."""
    from .._common import SpherePWaveTimeStep as _s
    return _s(radius, density, young)


def getStress2D(z_dim=1, area=0):
    """Love–Weber stress of the 2D assembly (SudoDEM2D's ``getStress2D``):
    ``σ = −(1/(A·z_dim)) Σ_c f ⊗ l`` over the contacts, ``f`` the force on the second body and
    ``l`` the branch vector from the first body's centre (the contact point for a wall) to the
    second's; **compression is negative** (as :func:`sudodem.utils.getStress`). ``A`` is ``area``
    (not in SudoDEM2D) or, ``area`` ≤ 0 (default), the periodic cell's area in a periodic scene
    (as SudoDEM2D), else the area of the box enclosing the disks; ``z_dim`` (> 0) the out-of-plane thickness the disks' masses were
    given with. Returns a ``Matrix2`` (zero without particles)."""
    from ..minieigen import Matrix2
    import math
    z = _a.real("z_dim", z_dim)
    if not (math.isfinite(z) and z > 0):
        raise ValueError(f"z_dim = {z} is out of range: must be a finite number > 0")
    s = _core._stress(2, _a.real("area", area))
    if s is None:
        return Matrix2()
    return Matrix2(s[0][0] / z, s[0][1] / z, s[1][0] / z, s[1][1] / z)


def getVoidRatio2D(cellArea=1):
    """Void ratio of the 2D assembly (SudoDEM2D's ``getVoidRatio2D``):
    ``e = (A − A_p)/A_p`` with ``A_p`` the disks' total area (:func:`getParticleVolume2D`) and
    ``A = cellArea`` (SudoDEM2D's default 1; ≤ 0: the box enclosing the disks). NaN without
    particles."""
    e = _core._void_ratio(2, _a.real("cellArea", cellArea))
    return float("nan") if e is None else e


def getParticleVolume2D():
    """Total area of the particles (disks; walls excluded), SudoDEM2D's ``getParticleVolume2D``:
    the 2D "volume" (per unit thickness)."""
    return _core._particles_volume(2)


def getFabricTensorCN2D():
    """Fabric tensor of the contact normals of the particle–particle contacts (SudoDEM2D's
    ``getFabricTensorCN2D``): ``F = (1/N_c) Σ n ⊗ n`` (trace 1), a ``Matrix2`` (zero without
    contacts)."""
    from ..minieigen import Matrix2
    t = _core._fabric(2, float("nan"))
    if t is None:
        return Matrix2()
    f = t[0]
    return Matrix2(f[0][0], f[0][1], f[1][0], f[1][1])


def getFabricTensorPO2D():
    """Particle-orientation fabric of the 2D superellipses (SudoDEM2D's ``getFabricTensorPO2D``):
    ``F = (1/N) Σ u ⊗ u`` over the N superellipses whose long axis is defined, ``u`` the unit
    vector of the long axis in the world frame (the body's x axis when ``rx⁺ + rx⁻ ≥ ry⁺ + ry⁻``,
    its y axis otherwise); disks and circles (equal axes) have no long axis and are left out.
    Trace 1; a ``Matrix2`` (zero when no particle has a long axis)."""
    import math
    from ..minieigen import Matrix2
    from .._core import Superellipse
    f = [0.0, 0.0, 0.0]
    n = 0
    for b in _O().bodies:
        if b is None or not isinstance(b.shape, Superellipse):
            continue
        r = list(b.shape.rxy)
        lx, ly = r[0] + r[1], r[2] + r[3]
        if abs(lx - ly) <= 1e-12 * max(lx, ly):
            continue
        t = float(b.state.ori) + (0.0 if lx > ly else 0.5 * math.pi)
        c, s = math.cos(t), math.sin(t)
        f[0] += c * c
        f[1] += c * s
        f[2] += s * s
        n += 1
    if n == 0:
        return Matrix2()
    return Matrix2(f[0] / n, f[1] / n, f[1] / n, f[2] / n)


def avgNumInteractions(cutoff=0.0, skipFree=False, considerClumps=False):
    """Coordination number ``Z = 2C/N`` of the 2D particles (as :func:`sudodem.utils.avgNumInteractions`)."""
    z = _core._coordination(2, _a.real("cutoff", cutoff), _a.boolean("skipFree", skipFree),
                            _a.boolean("considerClumps", considerClumps))
    return 0.0 if z is None else z


def getMeanCN():
    """Mean coordination number of the 2D particles, ``2C/N`` (SudoDEM2D's ``getMeanCN``)."""
    return avgNumInteractions()


def growParticles(multiplier, updateMass=True, dynamicOnly=True):
    """Scale every 2D particle (disks, superellipses) by ``multiplier`` about its mass centre;
    with ``updateMass`` mass × multiplier² and polar inertia × multiplier⁴ (the body's density
    and thickness kept). Walls are left alone. Returns the number of bodies grown."""
    return _core._grow_particles(_a.real("multiplier", multiplier), _a.boolean("updateMass", updateMass),
                                 _a.boolean("dynamicOnly", dynamicOnly), 2)


def changeParticleSize2D(alpha):
    """SudoDEM2D's ``changeParticleSize2D``: scale every dynamic particle by ``alpha`` (> 0)
    about its mass centre, masses and inertias following (:func:`growParticles`)."""
    return growParticles(alpha, True, True)
