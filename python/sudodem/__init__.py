"""sudodem: discrete element simulations of granular materials (SudoDEM's system, Rust core).

``from sudodem import *`` gives ``O`` (the 3D simulation), every engine, functor and material
class, ``utils`` and its body constructors (``sphere``, ``wall``), and the value types
``Vector3``, ``Quaternion``. The 2D namespace is :mod:`sudodem.dim2`.
"""
import atexit as _atexit
import math as _math

from . import _labels  # noqa: F401  (records Python's builtins before any label is set)
from . import _core
from ._core import (
    Vector3, Vector2, Quaternion, Omega, Body, State, Sphere, Wall, Disk, Interaction, ScGeom, FrictPhys,
    Material, FrictMat, RolFrictMat, SuperquadricsMat, PolySuperellipsoidMat,
    Superquadrics, PolySuperellipsoid, ContactGeometry,
    Bo1_Superquadrics_Aabb, Bo1_PolySuperellipsoid_Aabb,
    Ig2_Superquadrics_Superquadrics_SuperquadricsGeom, Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom,
    Ig2_Wall_Superquadrics_SuperquadricsGeom, Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom,
    Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys,
    Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys,
    SuperquadricsLaw, PolySuperellipsoidLaw,
    GJKParticleMat, GJKParticle, Facet, Capsule, Clump,
    Bo1_GJKParticle_Aabb, Bo1_Facet_Aabb, Bo1_Capsule_Aabb, Ig2_GJKParticle_GJKParticle_GJKParticleGeom,
    Ig2_Wall_GJKParticle_GJKParticleGeom, Ig2_Facet_GJKParticle_GJKParticleGeom, Ig2_Facet_Sphere_ScGeom,
    Ig2_Facet_Superquadrics_SuperquadricsGeom, Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom,
    Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys, GJKParticleLaw,
    Functor, BoundFunctor, IGeomFunctor, IPhysFunctor, LawFunctor,
    Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Bo1_Disk_Aabb,
    Ig2_Sphere_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom6D, Ig2_Wall_Sphere_ScGeom, Ig2_Disk_Disk_ScGeom, Ig2_Wall_Disk_ScGeom,
    Ip2_FrictMat_FrictMat_FrictPhys, Ip2_RolFrictMat_RolFrictMat_RolFrictPhys,
    Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceLaw,
    SuperquadricsMat2, PolySuperellipsoidMat2, GJKParticleMat2,
    Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
    Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2, Ig2_Wall_Superquadrics_SuperquadricsGeom2,
    Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys, SuperquadricsLaw2,
    Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys, PolySuperellipsoidLaw2,
    Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys, GJKParticleLaw2,
    Engine, ForceResetter, InsertionSortCollider, InteractionLoop, NewtonIntegrator, PyRunner,
    TranslationEngine, RotationEngine, ForceEngine,
    CompressionEngine, PeriTriaxController, PeriIsoCompressor, Peri3dController,
    HarmonicMotionEngine, HarmonicRotationEngine, HelixEngine, CombinedKinematicEngine, StepDisplacer,
    TorqueEngine, GravityEngine, CentralGravityEngine, AxialGravityEngine,
    setNumThreads,
    Node, TriElement, FEMdriver, FlexCompressionEngine, Bo1_TriElement_Aabb,
    Ig2_TriElement_Sphere_ScGeom, Ig2_TriElement_PolySuperellipsoid_ScGeom, Ig2_TriElement_Superquadrics_ScGeom,
    Ig2_TriElement_GJKParticle_ScGeom, Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys,
    Ip2_RolFrictMat_SuperquadricsMat_FrictPhys, Ip2_RolFrictMat_GJKParticleMat_FrictPhys,
)

from .minieigen import Vector6, Vector2i, Vector3i, Vector6i, Matrix2, Matrix3, Matrix6, AlignedBox2, AlignedBox3  # noqa: E402

__version__ = _core.__version__

#: SudoDEM's names of the geometry and physics records of superquadric contacts: the same views
#: (``PenetrationDepth``, ``contactAngle``, ``normal``, ``point1``... / ``kn``, ``ks``, ``normalForce``...).
PolySuperellipsoidGeom = SuperquadricsGeom = GJKParticleGeom = ScGeom
PolySuperellipsoidPhys = SuperquadricsPhys = GJKParticlePhys = FrictPhys
#: The Hertz–Mindlin records: the same view, with ``kno``, ``kso``, ``usElastic``, ``usTotal``, ``radius``.
MindlinPhys = SuperquadricsHertzMindlinPhys = FrictPhys
SuperquadricsGeom2 = ScGeom
#: ``Ig2_Facet_Sphere_ScGeom6D``: the same functor as ``Ig2_Facet_Sphere_ScGeom``.
Ig2_Facet_Sphere_ScGeom6D = Ig2_Facet_Sphere_ScGeom

#: The 3D simulation.
O = Omega(3)

from . import utils  # noqa: E402
from .utils import sphere, wall, unbalancedForce, kineticEnergy, defaultMaterial, PWaveTimeStep  # noqa: E402
from .utils import setContactFriction, calm  # noqa: E402
from . import _superquadrics_utils  # noqa: E402
from ._superquadrics_utils import (  # noqa: E402
    NewSuperquadrics, NewSuperquadrics2, NewSuperquadrics_rot, NewSuperquadrics_rot2,
    NewPolySuperellipsoid, NewPolySuperellipsoid_rot,
)
from . import _gjkparticle_utils  # noqa: E402
from ._gjkparticle_utils import (  # noqa: E402
    GJKSphere, GJKPolyhedron, GJKCone, GJKCylinder, GJKCuboid, NewGJKParticle, NewGJKParticle2,
)
from . import _fem_utils  # noqa: E402
from ._fem_utils import NewMembrane, CylindricalWall  # noqa: E402
from . import geom  # noqa: E402
from . import plot  # noqa: E402
from . import pov  # noqa: E402
from .pov import snapshot  # noqa: E402
from .utils import facet  # noqa: E402
from . import qt  # noqa: E402
from ._missing import NotYetAvailableError, placeholders as _placeholders  # noqa: E402
#: SudoDEM names of features still to come: each raises NotYetAvailableError naming itself.
_MISSING = _placeholders(3)
globals().update(_MISSING)
from ._cell import Cell  # noqa: E402
from . import _vtk as vtk  # noqa: E402
from ._vtk import VTKRecorder  # noqa: E402
import sys as _sys  # noqa: E402
_sys.modules.setdefault(__name__ + ".vtk", vtk)  # ``import sudodem.vtk``


def contact(a, b, algorithm="hybrid", warm=None, stats=False):
    """Contact geometry of two 3D bodies, in a scene or not (scene-free pair query): a
    :class:`ContactGeometry` (``PenetrationDepth``, ``normal`` from ``a`` to ``b``, ``contactPoint``,
    ``point1``, ``point2``, ``contactAngle``, ``iterations``, ``supportCalls``, ``usedGJK``,
    ``converged``) or None when they do not touch. ``algorithm``: ``'PCN'``, ``'GJK'`` or
    ``'hybrid'``; ``warm``: an initial normal guess (default: the line of mass centres).
    ``stats=True`` returns ``(geometry or None, dict of the search's work)``."""
    g, st = _core._contact(a, b, algorithm, warm)
    return (g, st) if stats else g


def contactStats(reset=False):
    """Narrow-phase statistics of the 3D scene since the start of the last ``O.run`` (dict:
    ``calls``, ``touching``, ``meanIterations``, ``p50Iterations``, ``p99Iterations``,
    ``maxIterations``, ``supportCalls``, ``gjk``, ``gjkFraction``, ``notConverged``, ``histogram``)."""
    return _core._contact_stats(3, reset)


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
    "Material", "FrictMat", "RolFrictMat", "SuperquadricsMat", "PolySuperellipsoidMat",
    "Superquadrics", "PolySuperellipsoid", "ContactGeometry",
    "PolySuperellipsoidGeom", "SuperquadricsGeom", "PolySuperellipsoidPhys", "SuperquadricsPhys",
    "Bo1_Superquadrics_Aabb", "Bo1_PolySuperellipsoid_Aabb",
    "Ig2_Superquadrics_Superquadrics_SuperquadricsGeom", "Ig2_PolySuperellipsoid_PolySuperellipsoid_PolySuperellipsoidGeom",
    "Ig2_Wall_Superquadrics_SuperquadricsGeom", "Ig2_Wall_PolySuperellipsoid_PolySuperellipsoidGeom",
    "Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys",
    "Ip2_PolySuperellipsoidMat_PolySuperellipsoidMat_PolySuperellipsoidPhys",
    "SuperquadricsLaw", "PolySuperellipsoidLaw",
    "GJKParticleMat", "GJKParticle", "Facet", "Capsule", "Clump", "GJKParticleGeom", "GJKParticlePhys",
    "Bo1_GJKParticle_Aabb", "Bo1_Facet_Aabb", "Bo1_Capsule_Aabb", "Ig2_GJKParticle_GJKParticle_GJKParticleGeom",
    "Ig2_Wall_GJKParticle_GJKParticleGeom", "Ig2_Facet_GJKParticle_GJKParticleGeom", "Ig2_Facet_Sphere_ScGeom",
    "Ig2_Facet_Sphere_ScGeom6D", "Ig2_Facet_Superquadrics_SuperquadricsGeom",
    "Ig2_Facet_PolySuperellipsoid_PolySuperellipsoidGeom", "Ip2_GJKParticleMat_GJKParticleMat_GJKParticlePhys", "GJKParticleLaw",
    "GJKSphere", "GJKPolyhedron", "GJKCone", "GJKCylinder", "GJKCuboid", "NewGJKParticle", "NewGJKParticle2",
    "geom", "facet",
    "NewSuperquadrics", "NewSuperquadrics2", "NewSuperquadrics_rot", "NewSuperquadrics_rot2",
    "NewPolySuperellipsoid", "NewPolySuperellipsoid_rot", "contact", "contactStats",
    "Functor", "BoundFunctor", "IGeomFunctor", "IPhysFunctor", "LawFunctor",
    "Bo1_Sphere_Aabb", "Bo1_Wall_Aabb",
    "Ig2_Sphere_Sphere_ScGeom", "Ig2_Sphere_Sphere_ScGeom6D", "Ig2_Wall_Sphere_ScGeom",
    "Ip2_FrictMat_FrictMat_FrictPhys", "Ip2_RolFrictMat_RolFrictMat_RolFrictPhys",
    "Law2_ScGeom_FrictPhys_CundallStrack", "RollingResistanceLaw",
    "SuperquadricsMat2", "PolySuperellipsoidMat2", "GJKParticleMat2",
    "Ip2_FrictMat_FrictMat_MindlinPhys", "Law2_ScGeom_MindlinPhys_Mindlin", "MindlinPhys",
    "SuperquadricsHertzMindlinPhys", "SuperquadricsGeom2",
    "Ig2_Superquadrics_Superquadrics_SuperquadricsGeom2", "Ig2_Wall_Superquadrics_SuperquadricsGeom2",
    "Ip2_SuperquadricsMat2_SuperquadricsMat2_HertzMindlinPhys", "SuperquadricsLaw2",
    "Ip2_PolySuperellipsoidMat2_PolySuperellipsoidMat2_HertzMindlinPhys", "PolySuperellipsoidLaw2",
    "Ip2_GJKParticleMat2_GJKParticleMat2_HertzMindlinPhys", "GJKParticleLaw2",
    "Engine", "ForceResetter", "InsertionSortCollider", "InteractionLoop", "NewtonIntegrator", "PyRunner",
    "TranslationEngine", "RotationEngine", "ForceEngine",
    "CompressionEngine", "PeriTriaxController", "PeriIsoCompressor", "Peri3dController",
    "HarmonicMotionEngine", "HarmonicRotationEngine", "HelixEngine", "CombinedKinematicEngine", "StepDisplacer",
    "TorqueEngine", "GravityEngine", "CentralGravityEngine", "AxialGravityEngine",
    "setNumThreads", "numThreads",
    "Node", "TriElement", "FEMdriver", "FlexCompressionEngine", "Bo1_TriElement_Aabb", "Ig2_TriElement_Sphere_ScGeom",
    "Ig2_TriElement_PolySuperellipsoid_ScGeom", "Ig2_TriElement_Superquadrics_ScGeom", "Ig2_TriElement_GJKParticle_ScGeom",
    "Ip2_RolFrictMat_PolySuperellipsoidMat_FrictPhys", "Ip2_RolFrictMat_SuperquadricsMat_FrictPhys",
    "Ip2_RolFrictMat_GJKParticleMat_FrictPhys", "NewMembrane", "CylindricalWall",
    "vtk", "VTKRecorder", "Cell", "qt", "Vector6", "Vector2i", "Vector3i", "Vector6i", "Matrix2", "Matrix3", "Matrix6", "AlignedBox2", "AlignedBox3", "NotYetAvailableError", "setContactFriction", "calm",
] + sorted(_MISSING)
