"""SudoDEM2D's ``sudodem._superellipse_utils``: 2D superellipse and poly-superellipse bodies
(paper Eqs. 10–11). A body's state sits at the shape's mass centre (the origin until
``b.state.pos`` is set) with the shape's orientation; mass = density × area × ``z_dim``, polar
inertia = density × ``z_dim`` × ∫r² dA (the shape view's ``getInertia()``). ``eps`` ∈ [0.1, 1.9]
as in 3D (1: an ellipse; small: a rectangle with rounded corners; above 1: pointed)."""
import math as _math
import random as _random

from .. import _args as _a
from .. import _core

__all__ = ["NewSuperellipse", "NewSuperellipse_rot", "NewPolySuperellipse", "NewPolySuperellipse_rot", "setSeed"]

_rng = _random.Random()


def setSeed(seed):
    """Seed the random orientations of ``rotate=True``."""
    _rng.seed(seed)


def _material(mat):
    from . import O
    from .._common import resolve_material
    return resolve_material(O, mat)


def _body(rxy, eps, mat, angle, z_dim, color):
    return _core._superellipse([_a.real(n, r) for n, r in zip(("rx", "ry") if len(rxy) == 2 else
                                                              ("rx+", "rx-", "ry+", "ry-"), rxy)],
                               _a.real("eps", eps), _material(mat), angle=_a.real("angle", angle),
                               z_dim=_a.real("z_dim", z_dim), color=_a.color(color))


def NewSuperellipse(rx, ry, eps, mat, rotate=False, isSphere=False, z_dim=1.0, color=None):
    """A superellipse |x/rx|^(2/eps) + |y/ry|^(2/eps) = 1 of material ``mat`` (a Material, id or
    label); ``rotate``: a random orientation. ``isSphere`` is accepted (SudoDEM's flag; no effect)."""
    _a.boolean("rotate", rotate)
    _a.boolean("isSphere", isSphere)
    angle = _rng.uniform(0.0, 2.0 * _math.pi) if rotate else 0.0
    return _body([rx, ry], eps, mat, angle, z_dim, color)


def NewSuperellipse_rot(rx, ry, eps, mat, angle, isSphere=False, z_dim=1.0, color=None):
    """A superellipse turned by ``angle`` (rad)."""
    _a.boolean("isSphere", isSphere)
    return _body([rx, ry], eps, mat, angle, z_dim, color)


def NewPolySuperellipse(eps, rxy, mat, rotate=False, isSphere=False, z_dim=1.0, color=None):
    """A poly-superellipse: half-lengths ``rxy = [rx+, rx-, ry+, ry-]`` per half-axis (Eq. 11 per
    quadrant); its mass centre is not its geometric centre."""
    _a.boolean("rotate", rotate)
    _a.boolean("isSphere", isSphere)
    rxy = list(rxy)
    if len(rxy) != 4:
        raise ValueError(f"rxy has {len(rxy)} half-lengths: a poly-superellipse needs 4 (rx+, rx-, ry+, ry-)")
    angle = _rng.uniform(0.0, 2.0 * _math.pi) if rotate else 0.0
    return _body(rxy, eps, mat, angle, z_dim, color)


def NewPolySuperellipse_rot(eps, rxy, mat, angle, isSphere=False, z_dim=1.0, color=None):
    """A poly-superellipse turned by ``angle`` (rad)."""
    _a.boolean("isSphere", isSphere)
    rxy = list(rxy)
    if len(rxy) != 4:
        raise ValueError(f"rxy has {len(rxy)} half-lengths: a poly-superellipse needs 4 (rx+, rx-, ry+, ry-)")
    return _body(rxy, eps, mat, angle, z_dim, color)
