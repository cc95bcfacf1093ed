"""sudodem: discrete element simulations of granular materials (SudoDEM's system, Rust core).

``from sudodem import *`` gives ``O`` (the 3D simulation), every engine, functor and material
class, ``utils`` and its body constructors (``sphere``, ``wall``), and the value types
``Vector3``, ``Quaternion``. The 2D namespace is :mod:`sudodem.dim2`.
"""
import atexit as _atexit
import math as _math

from . import _core
from ._core import (
    Vector3, Vector2, Quaternion, Omega, Body, State, Sphere, Wall, Disk, Interaction, ScGeom, FrictPhys,
    Material, FrictMat, RolFrictMat,
    Functor, BoundFunctor, IGeomFunctor, IPhysFunctor, LawFunctor,
    Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Bo1_Disk_Aabb,
    Ig2_Sphere_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom6D, Ig2_Wall_Sphere_ScGeom, Ig2_Disk_Disk_ScGeom, Ig2_Wall_Disk_ScGeom,
    Ip2_FrictMat_FrictMat_FrictPhys, Ip2_RolFrictMat_RolFrictMat_RolFrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceLaw,
    Engine, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner,
    setNumThreads,
)

__version__ = _core.__version__

#: The 3D simulation.
O = Omega(3)

from . import utils  # noqa: E402
from .utils import sphere, wall, unbalancedForce, kineticEnergy, defaultMaterial, PWaveTimeStep  # noqa: E402


def numThreads():
    """Number of worker threads in use."""
    return O.numThreads


def _stop_runs():
    for o in (O, Omega(2)):
        try:
            o.pause()
        except Exception:
            pass


_atexit.register(_stop_runs)

__all__ = [
    "O", "utils", "sphere", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial", "PWaveTimeStep",
    "Vector3", "Vector2", "Quaternion", "Omega", "Body", "State", "Sphere", "Wall", "Interaction", "ScGeom", "FrictPhys",
    "Material", "FrictMat", "RolFrictMat",
    "Functor", "BoundFunctor", "IGeomFunctor", "IPhysFunctor", "LawFunctor",
    "Bo1_Sphere_Aabb", "Bo1_Wall_Aabb",
    "Ig2_Sphere_Sphere_ScGeom", "Ig2_Sphere_Sphere_ScGeom6D", "Ig2_Wall_Sphere_ScGeom",
    "Ip2_FrictMat_FrictMat_FrictPhys", "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
    "Law2_ScGeom_FrictPhys_CundallStrack", "RollingResistanceLaw",
    "Engine", "ForceResetter", "InsertionSortCollider", "InteractionLoop", "NewtonIntegrator", "PyRunner",
    "setNumThreads", "numThreads",
]
