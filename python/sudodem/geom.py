"""Facet builders (SudoDEM's ``sudodem.geom``): lists of facet bodies forming containers."""
from . import _core
from .utils import facet

__all__ = ["facetBox", "facetCylinder"]


def _quat(o):
    if isinstance(o, _core.Quaternion):
        return o
    if isinstance(o, (tuple, list)) and len(o) == 2:
        axis, angle = o
        return _core.Quaternion(axis, angle)
    return _core.Quaternion(*o)


def facetBox(center, extents, orientation=None, wallMask=63, **kw):
    """The faces of the box of half-sizes ``extents`` about ``center`` (rotated by
    ``orientation``), two facets per face, as a list of facet bodies. ``wallMask`` selects the
    faces: bits 1 −x, 2 +x, 4 −y, 8 +y, 16 −z, 32 +z. Other keywords go to :func:`utils.facet`."""
    c = [float(x) for x in center]
    e = [float(x) for x in extents]
    if len(c) != 3 or len(e) != 3:
        raise ValueError("center and extents must have 3 components")
    if not all(x > 0 for x in e):
        raise ValueError(f"extents = {e} is out of range: each half-size must be > 0")
    if not (isinstance(wallMask, int) and 0 <= wallMask <= 63):
        raise ValueError(f"wallMask = {wallMask} is out of range: must be an int in 0..63")
    q = _quat(orientation) if orientation is not None else None

    def corner(sx, sy, sz):
        p = _core.Vector3(sx * e[0], sy * e[1], sz * e[2])
        if q is not None:
            p = q * p
        return (c[0] + p[0], c[1] + p[1], c[2] + p[2])

    faces = [
        (1, [(-1, -1, -1), (-1, 1, -1), (-1, 1, 1), (-1, -1, 1)]),
        (2, [(1, -1, -1), (1, -1, 1), (1, 1, 1), (1, 1, -1)]),
        (4, [(-1, -1, -1), (-1, -1, 1), (1, -1, 1), (1, -1, -1)]),
        (8, [(-1, 1, -1), (1, 1, -1), (1, 1, 1), (-1, 1, 1)]),
        (16, [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1)]),
        (32, [(-1, -1, 1), (-1, 1, 1), (1, 1, 1), (1, -1, 1)]),
    ]
    out = []
    for bit, quad in faces:
        if wallMask & bit:
            p = [corner(*s) for s in quad]
            out.append(facet([p[0], p[1], p[2]], **kw))
            out.append(facet([p[0], p[2], p[3]], **kw))
    return out


def facetCylinder(center, radius, height, orientation=None, segmentsNumber=10, wallMask=7, angleRange=None,
                  closeGap=False, radiusTopInner=-1, radiusBottomInner=-1, **kw):
    """The surface of the cylinder of ``radius`` and ``height`` about ``center``, its axis along
    z rotated by ``orientation``, as a list of facet bodies (YADE's ``geom.facetCylinder``): the
    side of ``segmentsNumber`` rectangular panels (two facets each) and the top and bottom as
    fans (annuli when ``radiusTopInner``/``radiusBottomInner`` > 0). ``wallMask`` selects the
    parts: bits 1 top, 2 bottom, 4 side. ``angleRange=(a0, a1)`` (radians) an open sector;
    ``closeGap`` closes it with two radial panels. Other keywords go to :func:`utils.facet`."""
    import math
    c = [float(x) for x in center]
    if len(c) != 3:
        raise ValueError("center must have 3 components")
    r, h = float(radius), float(height)
    if not (r > 0 and math.isfinite(r)):
        raise ValueError(f"radius = {radius} is out of range: must be a finite number > 0")
    if not (h > 0 and math.isfinite(h)):
        raise ValueError(f"height = {height} is out of range: must be a finite number > 0")
    if not (isinstance(segmentsNumber, int) and segmentsNumber >= 3):
        raise ValueError(f"segmentsNumber = {segmentsNumber} is out of range: must be an int >= 3")
    if not (isinstance(wallMask, int) and 0 <= wallMask <= 7):
        raise ValueError(f"wallMask = {wallMask} is out of range: must be an int in 0..7")
    a0, a1 = (0.0, 2 * math.pi) if angleRange is None else (float(angleRange[0]), float(angleRange[1]))
    if not (a1 > a0 and a1 - a0 <= 2 * math.pi + 1e-12):
        raise ValueError(f"angleRange = {angleRange} is out of range: must be (a0, a1) with 0 < a1 - a0 <= 2 pi")
    q = _quat(orientation) if orientation is not None else None

    def world(x, y, z):
        p = _core.Vector3(x, y, z)
        if q is not None:
            p = q * p
        return (c[0] + p[0], c[1] + p[1], c[2] + p[2])

    n = segmentsNumber
    ang = [a0 + (a1 - a0) * k / n for k in range(n + 1)]
    ring = lambda rad, z: [world(rad * math.cos(a), rad * math.sin(a), z) for a in ang]
    lo, hi = ring(r, -h / 2), ring(r, h / 2)
    out = []
    if wallMask & 4:
        for k in range(n):
            out.append(facet([lo[k], lo[k + 1], hi[k + 1]], **kw))
            out.append(facet([lo[k], hi[k + 1], hi[k]], **kw))
    for bit, z, inner in ((1, h / 2, radiusTopInner), (2, -h / 2, radiusBottomInner)):
        if not wallMask & bit:
            continue
        outer = ring(r, z)
        if inner is not None and inner > 0:
            if inner >= r:
                raise ValueError(f"inner radius {inner} must be smaller than radius = {r}")
            ins = ring(float(inner), z)
            for k in range(n):
                out.append(facet([ins[k], outer[k], outer[k + 1]], **kw))
                out.append(facet([ins[k], outer[k + 1], ins[k + 1]], **kw))
        else:
            cz = world(0.0, 0.0, z)
            for k in range(n):
                out.append(facet([cz, outer[k], outer[k + 1]], **kw))
    if closeGap and angleRange is not None and a1 - a0 < 2 * math.pi - 1e-12:
        for k in (0, n):
            axis_lo, axis_hi = world(0.0, 0.0, -h / 2), world(0.0, 0.0, h / 2)
            out.append(facet([axis_lo, lo[k], hi[k]], **kw))
            out.append(facet([axis_lo, hi[k], axis_hi], **kw))
    return out
