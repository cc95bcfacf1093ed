"""Auxiliary functions of the 3D namespace (SudoDEM's ``sudodem.utils``): body constructors and
global measures of the scene."""
from . import _core
from ._core import Vector3, Quaternion  # noqa: F401  (SudoDEM scripts use them through utils)
from ._common import defaultMaterial, randomColor, resolve_material
from . import _args as _a

__all__ = ["sphere", "capsule", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial", "randomColor", "PWaveTimeStep",
           "aabbExtrema", "voxelPorosity", "facet", "setContactFriction", "calm", "getStress", "fabricTensor",
           "avgNumInteractions", "getMeanCN", "porosity"]


def _O():
    from . import O
    return O


def sphere(center, radius, dynamic=None, fixed=False, wire=False, color=None, highlight=False, material=-1, mask=1):
    """A sphere body at ``center`` (mass centre) of ``radius``; mass = density·volume of ``material``.

    ``fixed=True`` (or ``dynamic=False``) makes it non-dynamic. Returns a Body to append to ``O.bodies``.
    """
    mat = resolve_material(_O(), material)
    b = _core._sphere(center, _a.real("radius", radius), mat, _a.optional_boolean("dynamic", dynamic),
                      _a.boolean("fixed", fixed), _a.mask(mask), _a.color(color))
    b.shape.wire, b.shape.highlight = _a.boolean("wire", wire), _a.boolean("highlight", highlight)
    return b


def capsule(center, radius, halfLength, orientation=None, dynamic=None, fixed=False, wire=False, color=None,
            highlight=False, material=-1, mask=1):
    """A capsule body (not a SudoDEM shape: an extension): the segment of half-length
    ``halfLength`` along the body's z axis, centred on ``center``, swept by a ball of ``radius``
    (total length ``2*(halfLength + radius)``). ``orientation`` (a Quaternion) turns the axis.
    Mass = density·(2πr²h + 4/3 πr³), inertia in closed form. It meets every other shape through
    the GJK particle functors (``Ig2_GJKParticle_GJKParticle_GJKParticleGeom``,
    ``Ig2_Wall_GJKParticle_GJKParticleGeom``, ``Ig2_Facet_GJKParticle_GJKParticleGeom``) and is
    bounded by ``Bo1_Capsule_Aabb``."""
    mat = resolve_material(_O(), material)
    b = _core._capsule(center, _a.real("radius", radius), _a.real("halfLength", halfLength), mat, orientation,
                       _a.optional_boolean("dynamic", dynamic), _a.boolean("fixed", fixed), _a.mask(mask),
                       _a.color(color))
    b.shape.wire, b.shape.highlight = _a.boolean("wire", wire), _a.boolean("highlight", highlight)
    return b


def wall(position, axis, sense=0, color=None, material=-1, mask=1):
    """An infinite axis-aligned plane ``x[axis] = position`` (always fixed). ``sense`` is the
    interacting side: +1 positive, -1 negative, 0 both. ``position`` may be a number or a point."""
    mat = resolve_material(_O(), material)
    return _core._wall(position, _a.integer("axis", axis, 0, 2), _a.integer("sense", sense, -1, 1), mat, 3,
                       _a.mask(mask), _a.color(color))


def facet(vertices, dynamic=None, fixed=True, wire=True, color=None, highlight=False, noBound=False, material=-1,
          mask=1, chain=-1):
    """A fixed triangular facet from three world ``vertices`` (the body sits at their centroid);
    two-sided, usable by spheres (``Ig2_Facet_Sphere_ScGeom``) and GJK particles
    (``Ig2_Facet_GJKParticle_GJKParticleGeom``). ``wire``, ``highlight``, ``noBound``, ``chain`` are
    accepted for SudoDEM scripts (display/bookkeeping only)."""
    mat = resolve_material(_O(), material)
    if isinstance(vertices, (str, bytes)) or not hasattr(vertices, "__iter__"):
        raise TypeError(f"vertices must be three points (sequences of 3 numbers), got {type(vertices).__name__}")
    v = [tuple(_a.vector(f"vertices[{k}]", p, 3)) for k, p in enumerate(vertices)]
    b = _core._facet(v, mat, _a.optional_boolean("dynamic", dynamic), _a.boolean("fixed", fixed), _a.mask(mask),
                     _a.color(color))
    b.shape.wire, b.shape.highlight = _a.boolean("wire", wire), _a.boolean("highlight", highlight)
    return b


def unbalancedForce(useMaxForce=False):
    """Mean resultant force on dynamic bodies (contacts, applied forces and gravity) divided by
    the mean contact force (NaN without contacts)."""
    return _core._unbalanced_force(3)


def kineticEnergy(findMaxId=False):
    """Total kinetic energy (translational + rotational) of the dynamic bodies."""
    return _core._kinetic_energy(3)


def PWaveTimeStep():
    """Estimate of the critical time step of the scene."""
    from ._common import PWaveTimeStep as _p
    return _p(_O())


def aabbExtrema(cutoff=0.0, centers=False):
    """(min corner, max corner) of the bounded finite bodies' boxes."""
    import numpy as np
    O = _O()
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for b in O.bodies:
        r = getattr(b.shape, "radius", None)
        if r is None:
            continue
        p = np.array(b.state.pos)
        rr = 0.0 if centers else r
        lo = np.minimum(lo, p - rr)
        hi = np.maximum(hi, p + rr)
    return Vector3(lo), Vector3(hi)


def voxelPorosity(resolution=200, start=(0, 0, 0), end=(1, 1, 1)):
    """Porosity of the box [start, end] by voxel sampling: the fraction of voxel centres inside no
    particle (``resolution`` voxels along the longest side; spheres and superquadrics count)."""
    return _core._voxel_porosity(int(resolution), start, end)


def setContactFriction(angleRad):
    """Set the friction angle of the dynamic bodies' materials and of the existing contacts
    (tan of the smaller angle of the two materials): see :func:`sudodem._common.setContactFriction`."""
    from ._common import setContactFriction as _f
    _f(_O(), angleRad)


def calm(mask=-1):
    """Zero the velocities and angular velocities of the bodies whose mask shares a bit with ``mask``."""
    from ._common import calm as _f
    _f(_O(), mask)


def getStress(volume=0):
    """Love–Weber stress of the assembly, Eq. (38) of the paper: ``σ = −(1/V) Σ_c f ⊗ l`` over the
    contacts, ``f`` the force on the second body and ``l`` the branch vector from the first body's
    mass centre (from the contact point for walls and facets) to the second's; **compression is
    negative** (as SudoDEM/YADE). ``volume`` ≤ 0 (default 0) takes the volume of the box enclosing
    the particles. Returns a ``Matrix3`` (zero without particles)."""
    from .minieigen import Matrix3
    s = _core._stress(3, _a.real("volume", volume))
    return Matrix3(*s) if s is not None else Matrix3()


def fabricTensor(splitTensor=False, revertSign=False, thresholdForce=float("nan")):
    """Fabric tensor of the particle–particle contact normals, ``F = (1/N_c) Σ n ⊗ n`` (trace 1).
    With ``splitTensor=True`` returns ``(F_strong, F_weak)``: the sums over the contacts whose
    normal force is above / at most ``thresholdForce`` (NaN: the mean normal force), each divided
    by the same ``N_c`` (they add up to ``F``). ``revertSign`` is accepted for SudoDEM scripts: a
    fabric tensor has no sign to revert. Zero tensors without contacts."""
    from .minieigen import Matrix3
    t = _core._fabric(3, _a.real("thresholdForce", thresholdForce))
    if t is None:
        return (Matrix3(), Matrix3()) if splitTensor else Matrix3()
    f, strong, weak = (Matrix3(*m) for m in t)
    return (strong, weak) if _a.boolean("splitTensor", splitTensor) else f


def avgNumInteractions(cutoff=0.0, skipFree=False, considerClumps=False):
    """Coordination number ``Z = 2C/N`` of the particles (C particle–particle contacts, N
    particles; walls and facets are not particles). ``skipFree=True``: the mechanical coordination
    number ``(2C − N1)/(N − N0 − N1)`` (Thornton 2000) without the particles of 0 or 1 contact.
    ``cutoff`` in [0, 0.5): only particles whose centre is inside the particles' box shrunk by that
    fraction on each side. ``considerClumps`` is accepted (no clumps yet). 0 without particles."""
    z = _core._coordination(3, _a.real("cutoff", cutoff), _a.boolean("skipFree", skipFree))
    return 0.0 if z is None else z


def getMeanCN():
    """Mean coordination number of the particles, ``2C/N`` (``avgNumInteractions()``)."""
    return avgNumInteractions()


def porosity(volume=-1):
    """Porosity ``1 − V_particles/V`` (exact shape volumes); ``volume`` ≤ 0 (default) takes the box
    enclosing the particles. NaN without particles."""
    p = _core._porosity(3, _a.real("volume", volume))
    return float("nan") if p is None else p
