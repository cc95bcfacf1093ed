"""Auxiliary functions of the 2D namespace: ``disk``, ``wall``, global measures."""
from .. import _core
from .._common import defaultMaterial, randomColor, resolve_material

__all__ = ["disk", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial", "randomColor"]


def _O():
    from . import O
    return O


def disk(center, radius, z_dim=1.0, dynamic=None, fixed=False, wire=False, color=None, highlight=False, material=-1, mask=1):
    """A disk body at ``center`` of ``radius``; mass = density·area·z_dim."""
    mat = resolve_material(_O(), material)
    return _core._disk(center, radius, mat, z_dim, dynamic, fixed, mask, color)


def wall(position, axis, sense=0, color=None, material=-1, mask=1):
    """An infinite axis-aligned line ``x[axis] = position`` (axis 0 or 1), always fixed."""
    mat = resolve_material(_O(), material)
    return _core._wall(position, axis, sense, mat, 2, mask, color)


def unbalancedForce(useMaxForce=False):
    """Unbalanced force ratio of the 2D scene."""
    return _core._unbalanced_force(2)


def kineticEnergy(findMaxId=False):
    """Total kinetic energy of the 2D scene."""
    return _core._kinetic_energy(2)
