"""Import of geometry and packings (SudoDEM/YADE's ``sudodem.ymport``): ``stl`` reads a triangle
mesh (ASCII or binary STL) into facets with meshio (``pip install meshio`` or
``pip install sudodem[stl]``), so users bring their own hoppers, drums and channels."""
from . import _core
from .utils import facet

__all__ = ["stl"]


def stl(file, dynamic=None, fixed=True, wire=True, color=None, highlight=False, noBound=False, material=-1,
        scale=1.0, shift=(0.0, 0.0, 0.0), orientation=None, **kw):
    """The triangles of the STL ``file`` as a list of facet bodies (YADE's ``ymport.stl``): each
    vertex ``x`` is placed at ``orientation * (scale * x) + shift``. Degenerate triangles (zero
    area) are skipped. Other keywords go to :func:`utils.facet`."""
    import math
    try:
        import meshio
    except ImportError:
        raise ImportError("ymport.stl reads STL files with meshio: pip install meshio (or sudodem[stl])") from None
    sc = float(scale)
    if not (sc > 0 and math.isfinite(sc)):
        raise ValueError(f"scale = {scale} is out of range: must be a finite number > 0")
    sh = [float(x) for x in shift]
    if len(sh) != 3:
        raise ValueError(f"shift = {shift} must have 3 components")
    import os
    if not os.path.isfile(str(file)):
        raise FileNotFoundError(f"ymport.stl: no such file: {file}")
    try:
        mesh = meshio.read(str(file), file_format="stl")
    except Exception as e:
        raise ValueError(f"ymport.stl: cannot read {file} as STL: {e}") from None
    q = None
    if orientation is not None:
        from .geom import _quat
        q = _quat(orientation)
    pts = []
    for p in mesh.points:
        v = _core.Vector3(sc * float(p[0]), sc * float(p[1]), sc * float(p[2]))
        if q is not None:
            v = q * v
        pts.append((v[0] + sh[0], v[1] + sh[1], v[2] + sh[2]))
    out = []
    for block in mesh.cells:
        if block.type != "triangle":
            continue
        for tri in block.data:
            a, b, c = (pts[int(i)] for i in tri)
            u = [b[k] - a[k] for k in range(3)]
            w = [c[k] - a[k] for k in range(3)]
            n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            if n[0] ** 2 + n[1] ** 2 + n[2] ** 2 == 0.0:
                continue
            out.append(facet([a, b, c], dynamic=dynamic, fixed=fixed, wire=wire, color=color, highlight=highlight,
                             noBound=noBound, material=material, **kw))
    return out
