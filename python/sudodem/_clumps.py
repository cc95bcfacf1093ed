"""Clump templates and ``O.bodies.replaceByClumps`` (YADE's): spheres replaced by clumps of a
template, scaled to the sphere's volume, randomly oriented."""
import math
import random

from . import _core


class clumpTemplate:
    """A clump template (YADE's ``utils.clumpTemplate``): member radii ``relRadii`` and centres
    ``relPositions`` in the template's own units (scaled when a sphere is replaced)."""

    def __init__(self, relRadii=(), relPositions=()):
        r = [float(x) for x in relRadii]
        p = [tuple(float(c) for c in q) for q in relPositions]
        if not r or len(r) != len(p):
            raise ValueError("clumpTemplate: relRadii and relPositions must be non-empty and of the same length")
        if any(not (x > 0 and math.isfinite(x)) for x in r):
            raise ValueError(f"clumpTemplate: relRadii = {r} must be finite numbers > 0")
        if any(len(q) != 3 for q in p):
            raise ValueError("clumpTemplate: each of relPositions must have 3 components")
        self.relRadii, self.relPositions = r, p

    def __repr__(self):
        return f"clumpTemplate(relRadii={self.relRadii}, relPositions={self.relPositions})"


def _random_rotation(rng):
    """A uniformly distributed rotation (Shoemake's method) as a 3x3 row list."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    x, y, z, w = a * math.sin(2 * math.pi * u2), a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3), \
        b * math.cos(2 * math.pi * u3)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def replace_by_clumps(bodies, ctList, amounts, discretization=0, seed=None):
    """Replace ``amounts[i]`` (a fraction in [0, 1]) of the standalone spheres by clumps of the
    template ``ctList[i]``, each scaled so that its union volume (overlaps once) equals the
    sphere's, centred at the sphere's centre (the template's centroid there), randomly oriented,
    with the sphere's material, velocity and mask. Spheres are taken in id order. Returns
    ``[(clumpId, [memberIds]), ...]``."""
    from . import utils
    if len(ctList) != len(amounts):
        raise ValueError("replaceByClumps: ctList and amounts must have the same length")
    for k, t in enumerate(ctList):
        if not isinstance(t, clumpTemplate):
            raise TypeError(f"replaceByClumps: ctList[{k}] must be a clumpTemplate, got {type(t).__name__}")
    fr = [float(a) for a in amounts]
    if any(not (0.0 <= a <= 1.0) for a in fr) or sum(fr) > 1.0 + 1e-12:
        raise ValueError(f"replaceByClumps: amounts = {fr} must be fractions in [0, 1] adding up to at most 1")
    if any(isinstance(b.shape, _core.Disk) for b in bodies):
        raise ValueError("replaceByClumps replaces 3D spheres: in 2D clump disks with appendClumped")
    spheres = [b for b in bodies if isinstance(b.shape, _core.Sphere) and b.isStandalone and b.dynamic]
    n = len(spheres)
    counts = [int(math.floor(a * n + 1e-9)) for a in fr]
    rng = random.Random(seed)
    # each template's union volume and centroid in its own units
    unit = []
    for t in ctList:
        v, c, _ = _core._sphere_union_volume([list(p) for p in t.relPositions], t.relRadii, int(discretization))
        unit.append((v, c))
    out = []
    k = 0
    for ti, cnt in enumerate(counts):
        t, (v, c) = ctList[ti], unit[ti]
        for _ in range(cnt):
            s = spheres[k]
            k += 1
            r = s.shape.radius
            scale = (4.0 / 3.0 * math.pi * r ** 3 / v) ** (1.0 / 3.0)
            rot = _random_rotation(rng)
            centre, vel, mat, mask = tuple(s.state.pos), tuple(s.state.vel), s.material, s.mask
            omega = tuple(s.state.angVel)
            members = []
            for rr, p in zip(t.relRadii, t.relPositions):
                d = [scale * (p[q] - c[q]) for q in range(3)]
                w = [sum(rot[i][j] * d[j] for j in range(3)) for i in range(3)]
                m = utils.sphere(tuple(centre[q] + w[q] for q in range(3)), scale * rr, material=mat, mask=mask)
                # the sphere's rigid motion: v + ω × r
                m.state.vel = tuple(vel[0 + q] + (omega[(q + 1) % 3] * w[(q + 2) % 3] - omega[(q + 2) % 3] * w[(q + 1) % 3])
                                    for q in range(3))
                m.state.angVel = omega
                members.append(m)
            bodies.erase(s.id)
            out.append(bodies.appendClumped(members, discretization))
    return out
