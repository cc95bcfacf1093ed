"""A PNG picture of the 2D scene drawn with matplotlib (``sudodem.dim2.snapshot``): particles as
filled polygons of their outline (the support-map outline the VTK files use), walls as lines
across the particles' extent, finite walls as segments, optionally the contact force chains; in a
periodic scene the particles wrapped into the cell and the cell's edges."""
import os as _os

from .. import _core

__all__ = ["snapshot"]


def _bounds(outlines, fwalls):
    import numpy as np
    pts = [v for _, v in outlines] + [np.asarray(f) for f in fwalls]
    if not pts:
        return (-1.0, 1.0), (-1.0, 1.0)
    allp = np.vstack(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = 0.05 * max(hi[0] - lo[0], hi[1] - lo[1], 1e-12)
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


def snapshot(fileName="snapshot.png", resolution=16, colors=None, forceChains=False, dpi=120, width=8.0, title=None):
    """Draw the 2D scene to ``fileName`` (PNG, or any format matplotlib writes) and return the
    path. ``resolution``: outline vertices per particle / 4 (2..1000). ``colors``: ``None`` uses
    each body's ``shape.color``; a dict ``{id: (r, g, b)}`` or a callable ``body -> (r, g, b)``
    overrides it. ``forceChains``: draw each contact as a line between the two centres, width
    proportional to its normal force. ``width``: figure width in inches. Needs matplotlib."""
    if isinstance(resolution, bool) or int(resolution) != resolution or not 2 <= int(resolution) <= 1000:
        raise ValueError(f"resolution = {resolution!r} is out of range: must be an integer 2..1000")
    if not (float(dpi) > 0 and float(width) > 0):
        raise ValueError(f"dpi and width must be > 0, got dpi = {dpi!r}, width = {width!r}")
    try:
        import matplotlib
        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
        from matplotlib.collections import LineCollection, PolyCollection
    except ImportError as e:  # pragma: no cover - matplotlib is a test dependency
        raise ImportError("sudodem.dim2.snapshot needs matplotlib (pip install matplotlib)") from e
    from . import O, Wall, Fwall
    outlines = _core._outlines2d(int(resolution))
    fwalls, walls = [], []
    if O.periodic:
        h = O.cell.hSize
        a, b = (h[0, 0], h[1, 0]), (h[0, 1], h[1, 1])
        corners = [(0.0, 0.0), a, (a[0] + b[0], a[1] + b[1]), b]
        fwalls += [[corners[k], corners[(k + 1) % 4]] for k in range(4)]
    for b in O.bodies:
        if b is None:
            continue
        if isinstance(b.shape, Fwall):
            v1, v2 = b.shape.vertex1, b.shape.vertex2
            fwalls.append([(v1[0], v1[1]), (v2[0], v2[1])])
        elif isinstance(b.shape, Wall):
            walls.append((b.shape.axis, b.state.pos[b.shape.axis]))
    (x0, x1), (y0, y1) = _bounds(outlines, fwalls)

    def color_of(i):
        if colors is None:
            return tuple(O.bodies[i].shape.color)
        if callable(colors):
            return tuple(colors(O.bodies[i]))
        return tuple(colors.get(i, O.bodies[i].shape.color))

    aspect = (y1 - y0) / max(x1 - x0, 1e-300)
    fig, ax = plt.subplots(figsize=(float(width), max(1.0, min(4.0 * width, float(width) * aspect))))
    polys = PolyCollection([v for _, v in outlines], facecolors=[color_of(i) for i, _ in outlines],
                           edgecolors="k", linewidths=0.3)
    ax.add_collection(polys)
    segs = [list(map(tuple, f)) for f in fwalls]
    for axis, c in walls:
        segs.append([(c, y0), (c, y1)] if axis == 0 else [(x0, c), (x1, c)])
    if segs:
        ax.add_collection(LineCollection(segs, colors="0.2", linewidths=2.0))
    if forceChains:
        lines, fn = [], []
        for it in O.interactions:
            if not it.isReal:
                continue
            b1, b2 = O.bodies[it.id1], O.bodies[it.id2]
            p1 = it.geom.contactPoint if isinstance(b1.shape, (Wall, Fwall)) else b1.state.pos
            p2 = it.geom.contactPoint if isinstance(b2.shape, (Wall, Fwall)) else b2.state.pos
            if O.periodic:  # drawn from body 1 wrapped into the cell to body 2's image
                h, s = O.cell.hSize, it.cellDist
                w = O.cell.wrapPt(p1)
                d = [p2[k] + h[k, 0] * s[0] + h[k, 1] * s[1] - p1[k] for k in range(2)]
                p1, p2 = w, (w[0] + d[0], w[1] + d[1])
            lines.append([(p1[0], p1[1]), (p2[0], p2[1])])
            fn.append(abs(float(it.phys.normalForce.dot(it.geom.normal))))
        if lines:
            fmax = max(fn) or 1.0
            ax.add_collection(LineCollection(lines, colors="r", linewidths=[0.2 + 3.0 * f / fmax for f in fn]))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(title if title is not None else f"iter {O.iter}, t = {O.time:.4g} s, {len(outlines)} particles")
    d = _os.path.dirname(_os.fspath(fileName))
    if d:
        _os.makedirs(d, exist_ok=True)
    fig.savefig(fileName, dpi=float(dpi), bbox_inches="tight")
    plt.close(fig)
    return _os.fspath(fileName)
