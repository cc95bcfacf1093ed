"""Flexible membranes (SudoDEM's ``sudodem._fem_utils``, Section 3.3 of the paper).

A membrane is a set of nodes (``O.nodes``, :class:`sudodem.Node`) joined by constant-strain
triangles, each a body of shape :class:`sudodem.TriElement` in ``O.bodies``; ``FEMdriver`` moves the
nodes (elastic forces of ``young``, ``nu``, ``thickness``; contact forces split to the nodes by
the barycentric coordinates of the contact points; ``surfLoad``; gravity; local damping).

- :func:`NewMembrane` makes one triangle from three nodes;
- :func:`CylindricalWall` makes the lateral surface of a cylinder (a flexible membrane for
  triaxial tests, ``FlexCompressionEngine``).

Both return bodies for ``O.bodies.append``; the nodes they need are put in ``O.nodes`` at once.
"""
from . import _core
from ._common import resolve_material as _resolve_material
from . import _args as _a

__all__ = ["NewMembrane", "CylindricalWall", "membraneFromMesh"]


def _O():
    from . import O
    return O


def _half(v):
    x = _a.real("halfThick", v)
    if not x >= 0.0 or x == float("inf"):
        raise ValueError(f"halfThick = {x} is out of range: must be a finite number >= 0")
    return x


def _positive(name, v):
    x = _a.real(name, v)
    if not 0.0 < x < float("inf"):
        raise ValueError(f"{name} = {x} is out of range: must be a finite number > 0")
    return x


def _node_id(node, what):
    """The id in ``O.nodes`` of a node argument: a Node (appended if it is not in the scene yet),
    an int id, or a position (the node already at that position, or a new one there)."""
    O = _O()
    if isinstance(node, _core.Node):
        if node.id < 0:
            return O.nodes.append(node)
        return node.id
    if isinstance(node, bool):
        raise TypeError(f"{what} must be a Node, a node id or a position, got bool")
    if isinstance(node, int):
        n = len(O.nodes)
        if not 0 <= node < n:
            raise IndexError(f"{what} = {node} is out of range: O has {n} nodes")
        return node
    return _core._node_at(tuple(_a.vector(what, node, 3)))


def NewMembrane(node1, node2, node3, mat=-1, halfThick=0.0, color=None):
    """A membrane triangle (a body for ``O.bodies.append``) on three nodes.

    Each node is a :class:`sudodem.Node` (appended to ``O.nodes`` if it is not there yet), an id
    in ``O.nodes``, or a position: the node already at that position (to 1e-12) is used, else a
    new node is made there — so triangles built from shared corner positions form one connected
    membrane. ``mat``: the material (contacts with ``Ip2_RolFrictMat_*_FrictPhys``; its density
    times ``FEMdriver.thickness`` is the membrane's mass per area). ``halfThick``: radius of the ball
    swept over the triangle for contact detection (0: a flat triangle)."""
    ids = [_node_id(n, f"node{k + 1}") for k, n in enumerate((node1, node2, node3))]
    if len(set(ids)) != 3:
        raise ValueError(f"NewMembrane: the three nodes must differ (got node ids {ids})")
    m = _resolve_material(_O(), mat)
    return _core._tri_element(ids, m, _half(halfThick),
                              None if color is None else _a.color(color))


def membraneFromMesh(vertices, triangles, mat=-1, halfThick=0.0, color=None):
    """Membrane triangles (bodies for ``O.bodies.append``) of a mesh: ``vertices`` a list of
    positions (or an (n, 3) array), ``triangles`` a list of index triples into it (the normals
    follow their order). New nodes are made for the vertices (shared by the triangles)."""
    O = _O()
    ids = O.nodes.append([_core.Node(pos=tuple(_a.vector(f"vertices[{k}]", p, 3)))
                          for k, p in enumerate(vertices)])
    m = _resolve_material(O, mat)
    out = []
    for k, t in enumerate(triangles):
        t = [int(i) for i in t]
        if len(t) != 3 or not all(0 <= i < len(ids) for i in t):
            raise IndexError(f"triangles[{k}] = {t}: needs three indices in [0, {len(ids) - 1}]")
        out.append(_core._tri_element([ids[i] for i in t], m, _half(halfThick),
                                      None if color is None else _a.color(color)))
    return out


def CylindricalWall(bottomCenter, radius, height, elm_res, mat=-1, halfThick=0.0, color=None):
    """The lateral surface of a vertical cylinder (axis z from ``bottomCenter``) as a flexible
    membrane: ``elm_res`` nodes around, rows of nodes about as far apart as the nodes around
    (staggered, so the triangles are nearly equilateral), normals pointing out. Returns the
    triangles' bodies for ``O.bodies.append``; their nodes are in ``O.nodes`` (the bottom row at
    ``z = bottomCenter.z``, the top row at ``z + height``)."""
    c = tuple(_a.vector("bottomCenter", bottomCenter, 3))
    nodes, tris = _core._cylinder_mesh(c, _positive("radius", radius), _positive("height", height),
                                       _a.integer("elm_res", elm_res))
    return membraneFromMesh(nodes, tris, mat, halfThick, color)
