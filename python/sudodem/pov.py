"""POV-Ray export of a 3D scene and PNG snapshots rendered by the ``povray`` program.

``export(fileName)`` writes the scene as a ``.pov`` file: spheres, superellipsoids (POV-Ray's
``superellipsoid`` primitive, whose exponents ⟨e, n⟩ are SudoDEM's ⟨eps1, eps2⟩), poly-superellipsoids
(eight clipped superellipsoid octants, the two macros of Listing 2 of the SudoDEM paper), GJK
particles (at their given, outer dimensions: polyhedra as triangle meshes of their hull, cuboids,
cylinders and cones as POV-Ray primitives; the rounding of their edges by the margin is not drawn),
facets and membrane triangles as triangles and walls as planes, with a camera and lights placed from the bounds of the
particles. Each body has its ``shape.color`` (random per body at creation, as in SudoDEM; set it
to colour by kind or by a field), ``shape.wire`` bodies are drawn translucent, and
``sudodem.qt.Gl1_Wall.div = 0`` hides the walls. ``sudodem.snapshot(path)`` renders it to a PNG
when ``povray`` is installed (Debian/Ubuntu: ``apt-get install povray``).
"""
import math as _math
import os as _os
import shutil as _shutil
import subprocess as _subprocess
import tempfile as _tempfile

__all__ = ["export", "snapshot"]

MACROS = """// Poly-superellipsoid (Eqs. 7-8): eight superellipsoid octants (Listing 2 of the SudoDEM paper).
#macro octantSuper(ep1, ep2, rx, ry, rz, s1, s2, s3)
  superellipsoid { <ep1, ep2>
    clipped_by { plane { -s1*x, 0 } }
    clipped_by { plane { -s2*y, 0 } }
    clipped_by { plane { -s3*z, 0 } }
    scale <rx, ry, rz> }
#end
#macro polySuperEllipsoid(ep1, ep2, a1, a2, b1, b2, c1, c2)
  union {
    octantSuper(ep1, ep2, a2, b2, c2, -1, -1, -1)
    octantSuper(ep1, ep2, a1, b2, c2, 1, -1, -1)
    octantSuper(ep1, ep2, a2, b1, c2, -1, 1, -1)
    octantSuper(ep1, ep2, a1, b1, c2, 1, 1, -1)
    octantSuper(ep1, ep2, a2, b2, c1, -1, -1, 1)
    octantSuper(ep1, ep2, a1, b2, c1, 1, -1, 1)
    octantSuper(ep1, ep2, a2, b1, c1, -1, 1, 1)
    octantSuper(ep1, ep2, a1, b1, c1, 1, 1, 1)
  }
#end
"""




def _v(p):
    return "<%.9g, %.9g, %.9g>" % (p[0], p[1], p[2])


def _matrix(q, t):
    """POV-Ray ``matrix`` of the rotation ``q`` (Quaternion) followed by the translation ``t``."""
    r = q.toRotationMatrix()
    # POV-Ray multiplies row vectors: its 3x3 block is the transpose of R.
    vals = [r[0][0], r[1][0], r[2][0], r[0][1], r[1][1], r[2][1], r[0][2], r[1][2], r[2][2], t[0], t[1], t[2]]
    return "matrix <" + ", ".join("%.9g" % v for v in vals) + ">"


def _color(c, wire=False):
    """The pigment of a body of colour ``c`` (``shape.color``); ``shape.wire`` bodies translucent."""
    c = tuple(min(max(float(x), 0.0), 1.0) for x in c)
    if wire:
        return "pigment { color rgbt <%.4g, %.4g, %.4g, 0.75> }" % c
    return "pigment { color rgb <%.4g, %.4g, %.4g> }" % c


def _bounds(bodies):
    lo, hi = [_math.inf] * 3, [-_math.inf] * 3
    for b in bodies:
        p = b.state.pos
        r = 0.0
        s = b.shape
        for name in ("radius",):
            if hasattr(s, name):
                r = getattr(s, name)
        for k in range(3):
            lo[k] = min(lo[k], p[k] - r)
            hi[k] = max(hi[k], p[k] + r)
    if lo[0] == _math.inf:
        lo, hi = [-1.0] * 3, [1.0] * 3
    return lo, hi


def _cell_corners(O):
    """The 8 corners H·u (u ∈ {0, 1}³, bit k of the index = u_k) of the periodic cell."""
    h = O.cell.hSize
    return [[sum(h[r, k] * ((i >> k) & 1) for k in range(3)) for r in range(3)] for i in range(8)]


def export(fileName, O=None, width=800, height=600):
    """Write the 3D scene (or ``O``) as a POV-Ray file; returns the number of objects written.
    In a periodic scene the particles are drawn wrapped into the cell (``O.cell.wrapPt``) and
    the cell's edges as thin grey cylinders; the camera frames the cell."""
    from . import _core, qt
    if O is None:
        from . import O as _O
        O = _O
    bodies = list(O.bodies)
    particles = [b for b in bodies if not isinstance(b.shape, (_core.Wall, _core.Facet, _core.TriElement))]
    lo, hi = _bounds(particles)
    corners = _cell_corners(O) if O.periodic else []
    if corners:   # a periodic scene is framed by its cell (the particles are drawn wrapped into it)
        lo = [min(p[k] for p in corners) for k in range(3)]
        hi = [max(p[k] for p in corners) for k in range(3)]
    c = [(lo[k] + hi[k]) / 2 for k in range(3)]
    diag = max(_math.dist(lo, hi), 1e-9)
    eye = [c[0] + 0.9 * diag, c[1] - 1.4 * diag, c[2] + 0.8 * diag]
    out = ["// sudodem POV-Ray export: iteration %d, time %.9g s" % (O.iter, O.time),
           "#version 3.7;", "global_settings { assumed_gamma 1.0 }", MACROS,
           "camera { location %s look_at %s right x*%g/%g angle 40 sky z up z }" % (_v(eye), _v(c), width, height),
           "light_source { %s color rgb 1 }" % _v([eye[0] + diag, eye[1], eye[2] + 2 * diag]),
           "light_source { %s color rgb 0.5 shadowless }" % _v([c[0] - diag, c[1] + diag, c[2] + diag]),
           "background { color rgb <1, 1, 1> }"]
    n = 0
    if corners:
        # the cell's 12 edges: corners differing in one reduced coordinate
        rad = 1.5e-3 * diag
        for i in range(8):
            for k in range(3):
                j = i | (1 << k)
                if j != i:
                    out.append("cylinder { %s, %s, %.6g pigment { color rgb <0.3, 0.3, 0.3> } }"
                               % (_v(corners[i]), _v(corners[j]), rad))
    for b in bodies:
        s = b.shape
        col = _color(s.color, s.wire)
        first = len(out)
        if isinstance(s, _core.Sphere):
            out.append("sphere { %s, %.9g %s }" % (_v(b.state.pos), s.radius, col))
        elif isinstance(s, _core.Superquadrics):
            out.append("superellipsoid { <%.9g, %.9g> scale %s %s %s }"
                       % (s.eps1, s.eps2, _v(s.rxyz), _matrix(s.getOri(), s.getCentroid()), col))
        elif isinstance(s, _core.PolySuperellipsoid):
            r = s.rxyz
            out.append("object { polySuperEllipsoid(%.9g, %.9g, %s) %s %s }"
                       % (s.eps1, s.eps2, ", ".join("%.9g" % x for x in r), _matrix(s.getOri(), s.getCentroid()), col))
        elif isinstance(s, _core.GJKParticle):
            t = s.m_shapeType
            m = _matrix(s.getOri(), b.state.pos) if t != 1 else ""
            if t == 0:
                out.append("sphere { %s, %.9g %s }" % (_v(b.state.pos), s.m_radius, col))
            elif t == 1:
                v = s.m_vertices
                tris = " ".join("triangle { %s, %s, %s }" % (_v(v[i]), _v(v[j]), _v(v[k])) for i, j, k in s.m_faces)
                out.append("mesh { %s %s }" % (tris, col))
            elif t == 2:
                h, r = s.m_height, s.m_radius
                out.append("cone { <0, 0, %.9g>, %.9g, <0, 0, %.9g>, 0 %s %s }" % (-h / 4, r, 3 * h / 4, m, col))
            elif t == 3:
                h, r = s.m_height, s.m_radius
                out.append("cylinder { <0, 0, %.9g>, <0, 0, %.9g>, %.9g %s %s }" % (-h / 2, h / 2, r, m, col))
            else:
                e = s.extent
                out.append("box { %s, %s %s %s }" % (_v([-e[0], -e[1], -e[2]]), _v(e), m, col))
        elif isinstance(s, (_core.Facet, _core.TriElement)):
            v = s.vertices
            out.append("triangle { %s, %s, %s %s }" % (_v(v[0]), _v(v[1]), _v(v[2]), col))
        elif isinstance(s, _core.Wall):
            if qt.Gl1_Wall.div == 0:  # SudoDEM's way of hiding walls in its view
                continue
            # A finite slab over the particles' extent (+20 %), drawn only when the camera is on
            # the particles' side of it (a wall between the camera and the particles would hide
            # them).
            k, w = s.axis, b.state.pos[s.axis]
            side = s.sense if s.sense != 0 else (1 if c[k] >= w else -1)
            if (eye[k] - w) * side <= 0:
                continue
            a0 = [lo[i] - 0.2 * (hi[i] - lo[i]) for i in range(3)]
            a1 = [hi[i] + 0.2 * (hi[i] - lo[i]) for i in range(3)]
            a0[k], a1[k] = w - 1e-4 * diag, w
            out.append("box { %s, %s pigment { color rgb <0.85, 0.85, 0.8> } }" % (_v(a0), _v(a1)))
        else:
            continue
        if corners and len(out) > first and not isinstance(s, (_core.Wall, _core.Facet, _core.TriElement)):
            p = b.state.pos
            w = O.cell.wrapPt(p)
            d = [w[k] - p[k] for k in range(3)]
            if any(d):
                out[-1] = "object { %s translate %s }" % (out[-1], _v(d))
        n += 1
    d = _os.path.dirname(fileName)
    if d:
        _os.makedirs(d, exist_ok=True)
    with open(fileName, "w") as f:
        f.write("\n".join(out) + "\n")
    return n


def snapshot(path, width=800, height=600, O=None, keepPov=False):
    """Render the scene to the PNG ``path`` with POV-Ray (``povray`` on the PATH); raises
    ``RuntimeError`` with an install hint when it is missing. ``keepPov=True`` keeps the ``.pov``
    next to the PNG."""
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, int):
            raise TypeError(f"{name} must be an integer number of pixels, got {v!r}")
        if not 1 <= v <= 16384:
            raise ValueError(f"{name} = {v} is out of range: must be 1..16384 pixels")
    exe = _shutil.which("povray")
    if exe is None:
        raise RuntimeError("sudodem.snapshot needs the povray program: install it (Debian/Ubuntu: apt-get install "
                           "povray) or write the scene with sudodem.pov.export(file) and render it elsewhere")
    d = _os.path.dirname(_os.path.abspath(path))
    _os.makedirs(d, exist_ok=True)
    pov = _os.path.splitext(path)[0] + ".pov" if keepPov else _tempfile.mktemp(suffix=".pov", dir=d)
    export(pov, O=O, width=width, height=height)
    try:
        r = _subprocess.run([exe, "+I" + pov, "+O" + path, "+W%d" % width, "+H%d" % height, "+FN", "-D", "+A0.3",
                             "-V"], capture_output=True, text=True, timeout=600)
        if r.returncode != 0 or not _os.path.exists(path):
            raise RuntimeError("povray failed (exit %d): %s" % (r.returncode, r.stderr[-2000:]))
    finally:
        if not keepPov and _os.path.exists(pov):
            _os.remove(pov)
    return path
