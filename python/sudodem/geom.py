"""Facet builders (SudoDEM's ``sudodem.geom``): lists of facet bodies forming containers."""
from . import _core
from .utils import facet

__all__ = ["facetBox"]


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
