"""VTK output for ParaView (module ``sudodem.vtk``).

* :func:`VTKRecorder` — SudoDEM's engine name: a periodic engine writing the files every
  ``iterPeriod`` steps.
* :func:`export` — write the current state once.

Each recorder writes ``<fileName><stem>.<iteration>.<ext>`` and rewrites the collection
``<fileName><stem>.pvd`` (open it in ParaView to get the whole run):

* ``'particles'`` (or ``'spheres'``): ``.vtu``, every body but walls and facets as a closed
  triangulated surface in world coordinates, drawn from its support map on a
  ``resolution × 2·resolution`` latitude/longitude grid of directions
  (``2 + 2·resolution·(resolution − 1)`` points and ``4·resolution·(resolution − 1)`` triangles
  per body). Point data: ``id``, ``velocity``, ``angVel``, ``displacement`` (position minus
  the reference position), ``shapeKind`` (0 sphere, 3 superellipsoid, 4 poly-superellipsoid,
  5 GJK particle), ``color``, ``mass``.
* ``'contacts'``: ``.vtp``, one line per real interaction between the two bodies' positions
  (the contact point at a wall or facet end). Cell data: ``id1``, ``id2``, ``normalForce``
  (elastic plus viscous, along the normal), ``shearForce``, ``depth``, ``normal``.
* ``'boundaries'``: ``.vtu``, facets and membrane triangles as triangles, walls as squares on
  their plane covering the other bodies' box enlarged by 20 %. Cell data: ``id``, ``shapeKind``,
  ``color``.
* ``'membranes'`` (or ``'fem'``, 3D): ``.vtu``, the membrane nodes as points shared by their
  triangles. Point data: ``displacement`` (pos − refPos), ``velocity``, ``force`` (the node's
  total force of the last step), ``mass``, ``fixed``. Cell data: ``id``, ``area``, ``normal``,
  ``stress`` (Cauchy membrane stress tensor, world axes, Pa), ``principalStrain`` (the two
  principal Green–Lagrange strains), ``surfLoad``.

``fileName`` is a path prefix: ``'out/vtk/run'`` writes ``out/vtk/runparticles.1000.vtu``
(folders are created). This module writes the 3D scene; ``sudodem.dim2.vtk`` has the same two
functions for the 2D scene, which is written in the plane z = 0: particles as polygons of
``4·resolution`` vertices (their outline from the support map), contacts as lines, walls and
finite walls (``fwall``) as line cells; ``angVel`` is a scalar there.
"""
from . import _core

__all__ = ["VTKRecorder", "export", "RECORDERS"]

#: The recorder names accepted (``'all'`` stands for the three kinds).
RECORDERS = ("particles", "spheres", "contacts", "intr", "boundaries", "facets", "walls", "membranes", "fem", "all")


def _recorders(recorders):
    if isinstance(recorders, str):
        recorders = [recorders]
    out = []
    for r in recorders:
        if not isinstance(r, str):
            raise TypeError(f"recorders: names must be strings, got {type(r).__name__}")
        if r not in RECORDERS:
            raise ValueError(f"recorders: '{r}' is not a recorder name (one of {', '.join(RECORDERS)})")
        for k in (("particles", "contacts", "boundaries") if r == "all" else (r,)):
            if k not in out:
                out.append(k)
    return out


def _file_name(fileName):
    import os
    if not isinstance(fileName, (str, os.PathLike)) or not os.fspath(fileName):
        raise TypeError(f"fileName must be a non-empty path prefix (str or os.PathLike), got {fileName!r}")
    return os.fspath(fileName)


def _resolution(resolution):
    if isinstance(resolution, bool) or int(resolution) != resolution:
        raise TypeError(f"resolution must be an integer, got {resolution!r}")
    resolution = int(resolution)
    if not 2 <= resolution <= 1000:
        raise ValueError(f"resolution = {resolution} is out of range: must be 2..1000")
    return resolution


def export(fileName="out/vtk/run", recorders=("particles", "contacts", "boundaries"), resolution=8, _dim=3):
    """Write the current state of the 3D scene once (see the module's docstring for the files
    and their data). Returns the list of files written."""
    return _core._vtk_write(_file_name(fileName), _recorders(recorders), _resolution(resolution), dim=_dim)


def _record(fileName, recorders, resolution, dim=3):
    """What a :func:`VTKRecorder`'s command calls."""
    _core._vtk_write(fileName, recorders, resolution, dim=dim)


def VTKRecorder(fileName="out/vtk/run", iterPeriod=1000, recorders=("particles", "contacts", "boundaries"),
                resolution=8, _dim=3, **kw):
    """SudoDEM's ``VTKRecorder``: a :class:`PyRunner` writing the VTK files every ``iterPeriod``
    steps (``virtPeriod``, ``realPeriod``, ``nDo``, ``initRun``, ``label`` are passed on).
    Its command is a string naming the parameters, so it survives ``O.save``/``O.load``."""
    recs = _recorders(recorders)
    resolution = _resolution(resolution)
    fileName = _file_name(fileName)
    cmd = (f"__import__('sudodem._vtk', fromlist=['_record'])._record({fileName!r}, {recs!r}, {resolution!r}, "
           f"dim={int(_dim)})")
    return _core.PyRunner(command=cmd, iterPeriod=iterPeriod, **kw)
