"""The 2D namespace (SudoDEM2D): ``from sudodem.dim2 import *`` gives a 2D ``O``, the same engine,
functor and material classes, and ``utils`` with ``disk`` and ``wall``. Vectors are ``Vector2``,
angular velocities and orientations are numbers (radians per second, radians)."""
from .._core import (
    Vector2, Vector3, Omega, Body, State, Disk, Wall, Interaction, ScGeom, FrictPhys,
    Material, FrictMat, RolFrictMat,
    Functor, BoundFunctor, IGeomFunctor, IPhysFunctor, LawFunctor,
    Bo1_Disk_Aabb, Bo1_Wall_Aabb, Ig2_Disk_Disk_ScGeom, Ig2_Wall_Disk_ScGeom,
    Ip2_FrictMat_FrictMat_FrictPhys, Ip2_RolFrictMat_RolFrictMat_RolFrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceLaw,
    Engine, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner,
    setNumThreads,
)

#: The 2D simulation.
O = Omega(2)

from . import utils  # noqa: E402
from .utils import disk, wall, unbalancedForce, kineticEnergy, defaultMaterial  # noqa: E402

__all__ = [
    "O", "utils", "disk", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial",
    "Vector2", "Vector3", "Omega", "Body", "State", "Disk", "Wall", "Interaction", "ScGeom", "FrictPhys",
    "Material", "FrictMat", "RolFrictMat",
    "Functor", "BoundFunctor", "IGeomFunctor", "IPhysFunctor", "LawFunctor",
    "Bo1_Disk_Aabb", "Bo1_Wall_Aabb", "Ig2_Disk_Disk_ScGeom", "Ig2_Wall_Disk_ScGeom",
    "Ip2_FrictMat_FrictMat_FrictPhys", "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
    "Law2_ScGeom_FrictPhys_CundallStrack", "RollingResistanceLaw",
    "Engine", "ForceResetter", "InsertionSortCollider", "InteractionLoop", "NewtonIntegrator", "PyRunner",
    "setNumThreads",
]
