"""Auxiliary functions of the 3D namespace (SudoDEM's ``sudodem.utils``): body constructors and
global measures of the scene."""
from . import _core
from ._core import Vector3, Quaternion  # noqa: F401  (SudoDEM scripts use them through utils)
from ._common import defaultMaterial, randomColor, resolve_material
from . import _args as _a

__all__ = ["clumpTemplate", "sphere", "spheres", "capsule", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial", "randomColor", "PWaveTimeStep", "RayleighWaveTimeStep", "SpherePWaveTimeStep",
           "aabbExtrema", "voxelPorosity", "facet", "setContactFriction", "calm", "getStress", "fabricTensor",
           "avgNumInteractions", "getMeanCN", "porosity", "voidRatio", "normalShearStressTensors", "bodyStressTensors",
           "sumForces", "sumTorques", "forcesOnPlane", "forcesOnCoordPlane", "momentum", "angularMomentum", "psd",
           "growParticles", "growParticle", "aabbWalls"]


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


def spheres(centers, radii, material=-1, fixed=False, color=None, mask=1):
    """Many spheres at once (not in SudoDEM: a bulk constructor for large scenes): ``centers`` an
    (n, 3) array-like, ``radii`` an (n,) array-like or one number, all of one ``material``.
    Unlike :func:`sphere` the spheres go straight into ``O.bodies``; returns their ids (an (n,)
    numpy array). 10^6 spheres take about a second (a Python loop of ``sphere`` about a minute).
    Each sphere is checked as :func:`sphere` checks it; an error names the row and adds none."""
    import numpy as _np
    mat = resolve_material(_O(), material)
    c = _np.ascontiguousarray(_np.asarray(centers, dtype=float))
    if c.ndim != 2 or c.shape[1] != 3:
        raise ValueError(f"centers has shape {c.shape}: must be (n, 3)")
    r = _a.real("radii", radii) if _np.ndim(radii) == 0 else _np.ascontiguousarray(_np.asarray(radii, dtype=float))
    return _core._spheres(c, r, mat, _a.boolean("fixed", fixed), _a.mask(mask), _a.color(color))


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


def RayleighWaveTimeStep():
    """Rayleigh-wave time step estimate of the scene (Hertz–Mindlin contacts; see
    :func:`sudodem._common.RayleighWaveTimeStep`)."""
    from ._common import RayleighWaveTimeStep as _r
    return _r(_O())


def SpherePWaveTimeStep(radius, density, young):
    """P-wave time step ``radius * sqrt(density / young)`` of a sphere."""
    from ._common import SpherePWaveTimeStep as _s
    return _s(radius, density, young)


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
    negative** (as SudoDEM/YADE). ``volume`` ≤ 0 (default 0) takes the periodic cell's volume in a
    periodic scene (branch vectors then reach the periodic images), else the volume of the box
    enclosing the particles. Returns a ``Matrix3`` (zero without particles)."""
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
    fraction on each side. ``considerClumps=True``: a clump counts as one particle (at its mass
    centre) and the contacts between two clumps' members count once; else every member is a
    particle. 0 without particles."""
    z = _core._coordination(3, _a.real("cutoff", cutoff), _a.boolean("skipFree", skipFree),
                            _a.boolean("considerClumps", considerClumps))
    return 0.0 if z is None else z


def getMeanCN():
    """Mean coordination number of the particles, ``2C/N`` (``avgNumInteractions()``)."""
    return avgNumInteractions()


def porosity(volume=-1):
    """Porosity ``1 − V_particles/V`` (exact shape volumes); ``volume`` ≤ 0 (default) takes the box
    enclosing the particles. NaN without particles."""
    p = _core._porosity(3, _a.real("volume", volume))
    return float("nan") if p is None else p


def voidRatio(volume=-1):
    """Void ratio ``e = (V − V_particles)/V_particles = n/(1 − n)`` with the volume conventions of
    :func:`porosity` (exact shape volumes; ``volume`` ≤ 0, the default: the box enclosing the
    particles). NaN without particles."""
    e = _core._void_ratio(3, _a.real("volume", volume))
    return float("nan") if e is None else e


def normalShearStressTensors(compressionPositive=False, splitNormalTensor=False, thresholdForce=float("nan"), volume=0):
    """The Love–Weber stress split by the direction of the contact forces (YADE's
    ``normalShearStressTensors``, Thornton 2000): with ``f`` the force on the second body of a
    contact, ``n`` its normal and ``l`` its branch vector (as :func:`getStress`),
    ``σ_N = −(1/V) Σ (f·n) n ⊗ l`` and ``σ_T = −(1/V) Σ (f − (f·n) n) ⊗ l``, so that
    ``σ_N + σ_T == getStress(volume)`` exactly (YADE writes the branch as ``|l| n``: the same for
    spheres). Compression is negative unless ``compressionPositive=True`` (both tensors change
    sign). Returns ``(σ_N, σ_T)``; with ``splitNormalTensor=True``, ``(σ_N_strong, σ_N_weak, σ_T)``:
    the normal part of the contacts whose normal force ``f·n`` is above / at most
    ``thresholdForce`` (NaN: the mean normal force), which add up to ``σ_N``. ``volume`` (not in
    YADE, which takes the periodic cell's) ≤ 0: the box enclosing the particles. ``Matrix3``
    values, zeros without particles."""
    from .minieigen import Matrix3
    t = _core._normal_shear_stress(3, _a.real("volume", volume), _a.real("thresholdForce", thresholdForce))
    sign = -1.0 if _a.boolean("compressionPositive", compressionPositive) else 1.0
    split = _a.boolean("splitNormalTensor", splitNormalTensor)
    if t is None:
        return (Matrix3(), Matrix3(), Matrix3()) if split else (Matrix3(), Matrix3())
    n, strong, weak, shear = (Matrix3(*[[sign * x for x in row] for row in m]) for m in t)
    return (strong, weak, shear) if split else (n, shear)


def bodyStressTensors():
    """The stress of every body (YADE's ``bodyStressTensors``), a list of ``Matrix3`` indexed by
    body id: ``σ_b = (1/V_b) Σ_c f_c ⊗ (x_c − x_b)`` over the body's contacts, ``f_c`` the force on
    the body, ``x_c`` the contact point, ``x_b`` the mass centre, ``V_b`` the body's exact volume.
    Compression is negative, as :func:`getStress`, and the index order is getStress's (force
    first: YADE's ``l ⊗ f`` is the transpose, equal at moment equilibrium), so that
    ``Σ_b V_b σ_b = V · getStress(V)`` over the particles. Walls, facets and erased bodies get
    zeros."""
    from .minieigen import Matrix3
    return [Matrix3(*m) for m in _core._body_stresses(3)]


def sumForces(ids, direction):
    """Sum of the forces on the bodies ``ids`` (those of ``O.forces.f`` after the last step:
    contacts and applied forces, no gravity) projected on ``direction`` (normalised; YADE's
    ``sumForces``)."""
    return _core._sum_forces(ids, direction, 3)


def sumTorques(ids, axis, axisPt):
    """Moment about the axis through ``axisPt`` along ``axis`` (normalised) of the forces and
    torques on the bodies ``ids`` (YADE's ``sumTorques``): ``Σ (t_b + (x_b − axisPt) × f_b) · axis``."""
    return _core._sum_torques(ids, axis, axisPt, 3)


def forcesOnPlane(planePt, normal):
    """Force transmitted across the plane through ``planePt`` with normal ``normal`` (normalised;
    YADE's ``forcesOnPlane``): the sum over the contacts whose branch segment (from the first
    body's mass centre, or the contact point of a wall or facet, to the second body's mass centre)
    crosses the plane of the force (normal and shear, viscous included) on the body on the side
    ``normal`` points to. A compressed packing pushes that side along ``+normal``: for a uniform
    stress σ and a plane of area A it tends to ``−σ·normal·A``. Returns a ``Vector3``."""
    return _core._forces_on_plane(planePt, normal, 3)


def forcesOnCoordPlane(coord, axis):
    """:func:`forcesOnPlane` for the plane ``x[axis] = coord`` with normal along ``+axis``."""
    axis = _a.integer("axis", axis, 0, 2)
    pt = [0.0, 0.0, 0.0]
    pt[axis] = _a.real("coord", coord)
    n = [0.0, 0.0, 0.0]
    n[axis] = 1.0
    return forcesOnPlane(pt, n)


def momentum():
    """Linear momentum ``Σ m v`` of the bodies (all but erased ones; YADE's ``momentum``)."""
    return _core._momentum(3)


def angularMomentum(origin=(0, 0, 0)):
    """Angular momentum about ``origin`` of the bodies (YADE's ``angularMomentum``):
    ``Σ (x − origin) × m v + I ω``, the spin part in the world frame (principal moments rotated by
    the body's orientation)."""
    return _core._angular_momentum(origin, 3)


def psd(bins=5, mass=True, mask=-1):
    """Particle size distribution (YADE's ``psd``): ``(binsSizes, binsProc, binsSumCum)``, three
    lists of ``bins + 1`` numbers aligned on the bin edges. Sizes are equivalent diameters
    ``d = (6V/π)^(1/3)`` from each particle's exact volume (a sphere's diameter); ``binsSizes``
    are the edges ``d_min + i (d_max − d_min)/bins``; ``binsProc[0] = 0`` and ``binsProc[i]`` is
    the fraction (0–1, not percent) of the particles' mass (``mass=True``) or number in bin ``i``
    (``binsSizes[i-1] ≤ d < binsSizes[i]``, the last bin closed); ``binsSumCum[i]`` the fraction
    finer than ``binsSizes[i]`` (0 … 1: the grading curve). Particles are the non-wall, non-facet
    bodies whose mask shares a bit with ``mask``. Empty lists when none is selected."""
    r = _core._psd(_a.integer("bins", bins, 1, 10**6), _a.boolean("mass", mass), _a.mask(mask), 3)
    return ([], [], []) if r is None else r


def growParticles(multiplier, updateMass=True, dynamicOnly=True):
    """Scale every particle's shape by ``multiplier`` about its mass centre (YADE's
    ``growParticles``; spheres, superellipsoids, poly-superellipsoids, GJK particles with their
    margin, capsules; walls and facets are left alone), only the dynamic ones with
    ``dynamicOnly``. With ``updateMass`` the mass is the body's density (mass/old volume) times
    the new exact volume and the inertia that density times the new exact principal moments
    (doubling a sphere's radius: mass × 8, inertia × 32). Existing contacts keep the stiffness
    and radii they were made with. Returns the number of bodies grown."""
    return _core._grow_particles(_a.real("multiplier", multiplier), _a.boolean("updateMass", updateMass),
                                 _a.boolean("dynamicOnly", dynamicOnly), 3)


def growParticle(bodyID, multiplier, updateMass=True):
    """Scale body ``bodyID``'s shape by ``multiplier`` (as :func:`growParticles`); a wall or facet
    cannot be scaled (``ValueError``)."""
    _core._grow_particle(_a.integer("bodyID", bodyID, 0), _a.real("multiplier", multiplier),
                         _a.boolean("updateMass", updateMass), 3)


def aabbWalls(extrema=None, thickness=0, oversizeFactor=1.5, **kw):
    """Six walls around the particles (YADE's ``aabbWalls``, which returns six box bodies; sudodem
    has no box shape and returns six :func:`wall` bodies instead): the planes of the faces of the
    box ``extrema = (min corner, max corner)`` (``None``: the box enclosing the particles' shapes),
    in the order min x, max x, min y, max y, min z, max z, each interacting on the side of the
    particles (``sense`` +1 on the min faces, −1 on the max faces). ``thickness`` (≥ 0) and
    ``oversizeFactor`` (> 0) are accepted for YADE scripts: an infinite wall has neither. ``kw``
    (``material``, ``color``, ``mask``) go to :func:`wall`. The walls are not appended: use
    ``O.bodies.append(aabbWalls())``."""
    import math
    t = _a.real("thickness", thickness)
    f = _a.real("oversizeFactor", oversizeFactor)
    if not (math.isfinite(t) and t >= 0):
        raise ValueError(f"thickness = {t} is out of range: must be a finite number >= 0")
    if not (math.isfinite(f) and f > 0):
        raise ValueError(f"oversizeFactor = {f} is out of range: must be a finite number > 0")
    if extrema is None:
        box = _core._particles_box(3)
        if box is None:
            raise ValueError("extrema = None: there are no particles to wrap (give extrema=(min, max))")
        lo, hi = box
    else:
        if isinstance(extrema, (str, bytes)) or not hasattr(extrema, "__len__") or len(extrema) != 2:
            raise TypeError("extrema must be (min corner, max corner), two points of 3 numbers")
        lo, hi = _a.vector("extrema[0]", extrema[0], 3), _a.vector("extrema[1]", extrema[1], 3)
        for i in range(3):
            if not (math.isfinite(lo[i]) and math.isfinite(hi[i]) and lo[i] < hi[i]):
                raise ValueError(f"extrema = ({lo}, {hi}) is out of range: must be finite with min < max on every axis")
    walls = []
    for axis in range(3):
        walls.append(wall(lo[axis], axis, sense=1, **kw))
        walls.append(wall(hi[axis], axis, sense=-1, **kw))
    return walls


from ._clumps import clumpTemplate  # noqa: E402  (YADE's utils.clumpTemplate)
