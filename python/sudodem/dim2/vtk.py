"""VTK output of the 2D scene (``sudodem.dim2.vtk``): the functions of :mod:`sudodem.vtk` for
the 2D ``O``. Files are in the plane z = 0: particles (disks, superellipses) as polygons of
``4·resolution`` outline vertices, contacts as lines, walls and finite walls as line cells;
point data as in 3D with a scalar ``angVel``."""
from .. import _vtk

__all__ = ["VTKRecorder", "export", "RECORDERS"]

RECORDERS = _vtk.RECORDERS


def export(fileName="out/vtk/run", recorders=("particles", "contacts", "boundaries"), resolution=8):
    """Write the current state of the 2D scene once. Returns the list of files written."""
    return _vtk.export(fileName, recorders, resolution, _dim=2)


def VTKRecorder(fileName="out/vtk/run", iterPeriod=1000, recorders=("particles", "contacts", "boundaries"),
                resolution=8, **kw):
    """SudoDEM's ``VTKRecorder`` for the 2D scene: a :class:`PyRunner` writing the files every
    ``iterPeriod`` steps (``virtPeriod``, ``realPeriod``, ``nDo``, ``initRun``, ``label`` passed on)."""
    return _vtk.VTKRecorder(fileName, iterPeriod, recorders, resolution, _dim=2, **kw)
