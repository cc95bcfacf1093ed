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
    Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
    Superellipse, SuperellipseMat, Bo1_Superellipse_Aabb, Ig2_Superellipse_Superellipse_SuperellipseGeom,
    Ig2_Wall_Superellipse_SuperellipseGeom, Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys, SuperellipseLaw,
    contact2d, Fwall, Bo1_Fwall_Aabb, Ig2_Fwall_Disk_ScGeom, Ig2_Fwall_Superellipse_SuperellipseGeom, SuperellipseMat2, Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys, SuperellipseLaw2,
    Engine, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner,
    TranslationEngine, RotationEngine, ForceEngine,
    HarmonicMotionEngine, HarmonicRotationEngine, HelixEngine, CombinedKinematicEngine, StepDisplacer,
    TorqueEngine, GravityEngine, CentralGravityEngine, AxialGravityEngine,
    setNumThreads, PeriTriaxController, PeriIsoCompressor,
)

from .._core import Quaternion  # noqa: E402
from ..minieigen import Vector6, Vector2i, Vector3i, Vector6i, Matrix2, Matrix3, Matrix6, AlignedBox2, AlignedBox3  # noqa: E402

#: The 2D simulation.
O = Omega(2)
#: SudoDEM2D's records of superellipse contacts: the same views as disks'.
SuperellipseGeom, SuperellipsePhys = ScGeom, FrictPhys
from . import _superellipse_utils  # noqa: E402
from ._superellipse_utils import NewSuperellipse, NewSuperellipse_rot, NewPolySuperellipse, NewPolySuperellipse_rot  # noqa: E402
#: The Hertz–Mindlin record (the same view as FrictPhys, with kno, kso, usElastic, usTotal, radius).
MindlinPhys = FrictPhys

from . import utils  # noqa: E402
from .utils import disk, wall, fwall, unbalancedForce, kineticEnergy, defaultMaterial, setContactFriction, calm, PWaveTimeStep  # noqa: E402
from .. import qt, plot  # noqa: E402
from . import vtk  # noqa: E402
from .vtk import VTKRecorder  # noqa: E402
from .render import snapshot  # noqa: E402
from .._cell import Cell  # noqa: E402
from .._missing import NotYetAvailableError, placeholders as _placeholders  # noqa: E402
import sys as _sys  # noqa: E402
#: SudoDEM2D names of features still to come: each raises NotYetAvailableError naming itself.
_MISSING = _placeholders(2)
globals().update(_MISSING)
# ``import sudodem.qt``/``sudodem.plot`` in scripts run by sudodem2d map to sudodem.dim2.* (launcher).
_sys.modules.setdefault(__name__ + ".qt", qt)
_sys.modules.setdefault(__name__ + ".plot", plot)

__all__ = [
    "O", "utils", "disk", "wall", "unbalancedForce", "kineticEnergy", "defaultMaterial",
    "Vector2", "Vector3", "Omega", "Body", "State", "Disk", "Wall", "Interaction", "ScGeom", "FrictPhys",
    "Material", "FrictMat", "RolFrictMat",
    "Functor", "BoundFunctor", "IGeomFunctor", "IPhysFunctor", "LawFunctor",
    "Bo1_Disk_Aabb", "Bo1_Wall_Aabb", "Ig2_Disk_Disk_ScGeom", "Ig2_Wall_Disk_ScGeom",
    "Ip2_FrictMat_FrictMat_FrictPhys", "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
    "Law2_ScGeom_FrictPhys_CundallStrack", "RollingResistanceLaw",
    "Ip2_FrictMat_FrictMat_MindlinPhys", "Law2_ScGeom_MindlinPhys_Mindlin", "MindlinPhys",
    "Superellipse", "SuperellipseMat", "Bo1_Superellipse_Aabb", "Ig2_Superellipse_Superellipse_SuperellipseGeom",
    "Ig2_Wall_Superellipse_SuperellipseGeom", "Ip2_SuperellipseMat_SuperellipseMat_SuperellipsePhys", "SuperellipseLaw",
    "SuperellipseGeom", "SuperellipsePhys", "contact2d", "_superellipse_utils",
    "SuperellipseMat2", "Ip2_SuperellipseMat2_SuperellipseMat2_HertzMindlinPhys", "SuperellipseLaw2",
    "Fwall", "Bo1_Fwall_Aabb", "Ig2_Fwall_Disk_ScGeom", "Ig2_Fwall_Superellipse_SuperellipseGeom", "fwall",
    "NewSuperellipse", "NewSuperellipse_rot", "NewPolySuperellipse", "NewPolySuperellipse_rot",
    "Engine", "ForceResetter", "InsertionSortCollider", "InteractionLoop", "NewtonIntegrator", "PyRunner",
    "TranslationEngine", "RotationEngine", "ForceEngine",
    "HarmonicMotionEngine", "HarmonicRotationEngine", "HelixEngine", "CombinedKinematicEngine", "StepDisplacer",
    "TorqueEngine", "GravityEngine", "CentralGravityEngine", "AxialGravityEngine",
    "setNumThreads", "Quaternion", "Vector6", "Vector2i", "Vector3i", "Vector6i", "Matrix2", "Matrix3", "Matrix6", "AlignedBox2", "AlignedBox3", "setContactFriction", "calm", "qt", "NotYetAvailableError",
    "vtk", "VTKRecorder", "snapshot", "Cell", "PeriTriaxController", "PeriIsoCompressor",
] + sorted(_MISSING)
