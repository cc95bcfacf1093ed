"""The periodic cell, ``O.cell`` (YADE/SudoDEM's ``Cell``), used when ``O.periodic = True``.

The cell is spanned by the columns of ``hSize``; positions are not wrapped (a body leaving through
a face keeps moving and meets the others through their images), ``wrapPt`` gives the image inside
the cell. Each step the cell deforms by ``velGrad``: ``hSize ← exp(velGrad·dt)·hSize`` and ``trsf``
(the deformation gradient F accumulated since ``trsf`` was last set, e.g. to the identity after a
consolidation) likewise, so that for a constant ``velGrad`` ``hSize(t) = exp(t·velGrad)·hSize(0)``
exactly. With ``homoDeform`` > 0 (default 2) the bodies follow: their velocities are the mean field
``velGrad·x`` plus a fluctuation that the forces integrate (module ``sudodem`` docs, README
"Periodic cells"). In 2D matrices are ``Matrix2`` and vectors ``Vector2``.

Strain measures from F = ``trsf``: ``getDefGrad`` (F), ``getSmallStrain`` (½(F + Fᵀ) − I),
``getLagrangianStrain`` (½(FᵀF − I)), ``getEulerianAlmansiStrain`` (½(I − F⁻ᵀF⁻¹)),
``getRCauchyGreenDef`` (FᵀF), ``getLCauchyGreenDef`` (FFᵀ), ``getPolarDecOfDefGrad`` ((R, U) with
F = R·U), ``getRotation`` (R), ``getRightStretch`` (U), ``getLeftStretch`` (V = R U Rᵀ, F = V·R).
"""
from . import _core

__all__ = ["Cell"]


def _np():
    import numpy as np
    return np


class Cell:
    """A view on the periodic cell of the 2D or 3D scene (``O.cell``)."""

    __slots__ = ("_dim",)

    def __init__(self, dim=3):
        self._dim = int(dim)

    # ---- conversions
    def _mat(self, rows):
        from .minieigen import Matrix2, Matrix3
        n = self._dim
        if n == 2:
            return Matrix2(rows[0][0], rows[0][1], rows[1][0], rows[1][1])
        return Matrix3(*[rows[i][j] for i in range(3) for j in range(3)])

    def _vec(self, v):
        from .minieigen import Vector2, Vector3
        return Vector2(v[0], v[1]) if self._dim == 2 else Vector3(v[0], v[1], v[2])

    def _flat(self, m, name):
        """9 numbers by rows from a Matrix2/Matrix3, nested sequence or numpy array."""
        np = _np()
        n = self._dim
        try:
            a = np.array([[float(m[i, j]) for j in range(n)] for i in range(n)])
        except Exception:
            try:
                a = np.asarray(m, dtype=float)
            except Exception:
                raise TypeError(f"O.cell.{name} must be a {n}x{n} matrix, got {m!r}") from None
        if a.shape != (n, n):
            raise ValueError(f"O.cell.{name} must be a {n}x{n} matrix, got shape {a.shape}")
        full = np.eye(3)
        if name in ("velGrad", "nextVelGrad"):
            full = np.zeros((3, 3))
        full[:n, :n] = a
        return [float(x) for x in full.ravel()]

    def _get(self):
        return _core._cell_get(self._dim)

    def _F(self):
        np = _np()
        return np.array(self._get()["trsf"])[: self._dim, : self._dim]

    def _out(self, a):
        np = _np()
        full = np.eye(3)
        full[: self._dim, : self._dim] = a
        return self._mat(full.tolist())

    # ---- attributes
    @property
    def hSize(self):
        """Base vectors of the cell (columns)."""
        return self._mat(self._get()["hSize"])

    @hSize.setter
    def hSize(self, m):
        _core._cell_set(self._dim, "hSize", self._flat(m, "hSize"))

    @property
    def trsf(self):
        """Transformation accumulated since it was last set (deformation gradient F)."""
        return self._mat(self._get()["trsf"])

    @trsf.setter
    def trsf(self, m):
        _core._cell_set(self._dim, "trsf", self._flat(m, "trsf"))

    @property
    def velGrad(self):
        """Velocity gradient L deforming the cell (each step hSize ← exp(L dt) hSize)."""
        return self._mat(self._get()["velGrad"])

    @velGrad.setter
    def velGrad(self, m):
        _core._cell_set(self._dim, "velGrad", self._flat(m, "velGrad"))

    @property
    def nextVelGrad(self):
        """Velocity gradient that becomes ``velGrad`` at the start of the next step (``velGrad``
        itself when none is pending)."""
        d = self._get()
        return self._mat(d["nextVelGrad"] if d["nextVelGrad"] is not None else d["velGrad"])

    @nextVelGrad.setter
    def nextVelGrad(self, m):
        _core._cell_set(self._dim, "nextVelGrad", self._flat(m, "nextVelGrad"))

    @property
    def prevVelGrad(self):
        """Velocity gradient of the last step (read-only)."""
        return self._mat(self._get()["prevVelGrad"])

    @property
    def homoDeform(self):
        """> 0 (default 2): bodies follow the cell's deformation (mean-field velocity); 0: only the
        cell and the images move."""
        return self._get()["homoDeform"]

    @homoDeform.setter
    def homoDeform(self, v):
        if isinstance(v, bool) or int(v) != v:
            raise TypeError(f"O.cell.homoDeform must be an integer, got {v!r}")
        _core._cell_set(self._dim, "homoDeform", [float(v)])

    @property
    def refSize(self):
        """Reference size (the box given to ``setBox``)."""
        return self._vec(self._get()["refSize"])

    @refSize.setter
    def refSize(self, v):
        vals = [float(x) for x in v]
        if len(vals) != self._dim:
            raise ValueError(f"O.cell.refSize must have {self._dim} components, got {len(vals)}")
        vals += [1.0] * (3 - len(vals))
        _core._cell_set(self._dim, "refSize", vals)

    @property
    def size(self):
        """Current lengths of the base vectors."""
        np = _np()
        h = np.array(self._get()["hSize"])
        return self._vec(np.linalg.norm(h, axis=0).tolist())

    @property
    def hSize0(self):
        """The cell before the transformation accumulated in ``trsf``: trsf⁻¹·hSize."""
        np = _np()
        d = self._get()
        return self._mat((np.linalg.inv(np.array(d["trsf"])) @ np.array(d["hSize"])).tolist())

    @property
    def volume(self):
        """det(hSize): the cell's volume (area in 2D)."""
        np = _np()
        return float(np.linalg.det(np.array(self._get()["hSize"])))

    @property
    def shearTrsf(self):
        """hSize with unit columns (the skew and rotation of the cell)."""
        np = _np()
        h = np.array(self._get()["hSize"])
        return self._mat((h / np.linalg.norm(h, axis=0)).tolist())

    @property
    def unshearTrsf(self):
        """Inverse of ``shearTrsf``."""
        np = _np()
        h = np.array(self._get()["hSize"])
        return self._mat(np.linalg.inv(h / np.linalg.norm(h, axis=0)).tolist())

    # ---- methods
    def setBox(self, *size):
        """An axis-aligned box of the given edge lengths (a vector, or 3 — in 2D 2 — numbers);
        ``trsf`` is reset to the identity and ``refSize`` set."""
        if len(size) == 1:
            size = size[0]
        vals = [float(x) for x in size]
        if len(vals) != self._dim:
            raise ValueError(f"setBox: size must have {self._dim} components, got {len(vals)}")
        _core._cell_set(self._dim, "box", vals)

    def flipCell(self, flip=None):
        """Change the cell to an equivalent basis ``hSize·M`` (the same lattice of periodic images:
        the physics is unchanged) and re-express the interactions' ``cellDist`` in it. ``flip``:
        the integer matrix M (determinant 1); None: the reduced basis (every base vector's skew
        along another within ½; identity when already reduced). Returns M. ``trsf`` is kept. The
        integrator flips a sheared cell automatically when the reduced basis shrinks the bodies'
        spans in cell coordinates by 5 % or more (a square cell in simple shear: at γ ≈ 0.54)."""
        vals = None if flip is None else self._flat(flip, "flip")
        m = _core._cell_flip(self._dim, vals)
        return self._mat([[float(x) for x in r] for r in m])

    def _pt(self, p, name):
        np = _np()
        a = np.asarray([float(x) for x in p])
        if a.shape != (self._dim,):
            raise ValueError(f"{name}: the point must have {self._dim} components")
        return a

    def wrapPt(self, pt):
        """The image of ``pt`` inside the cell (reduced coordinates in [0, 1))."""
        np = _np()
        h = np.array(self._get()["hSize"])[: self._dim, : self._dim]
        x = self._pt(pt, "wrapPt")
        u = np.linalg.solve(h, x)
        return self._vec((x - h @ np.floor(u)).tolist() + [0.0])

    def wrap(self, pt):
        """The same as :meth:`wrapPt`."""
        return self.wrapPt(pt)

    def shearPt(self, pt):
        """``shearTrsf · pt``."""
        np = _np()
        s = np.array([[self.shearTrsf[i, j] for j in range(self._dim)] for i in range(self._dim)])
        return self._vec((s @ self._pt(pt, "shearPt")).tolist() + [0.0])

    def unshearPt(self, pt):
        """``unshearTrsf · pt``."""
        np = _np()
        s = np.array([[self.unshearTrsf[i, j] for j in range(self._dim)] for i in range(self._dim)])
        return self._vec((s @ self._pt(pt, "unshearPt")).tolist() + [0.0])

    def getDefGrad(self):
        """F = ``trsf``."""
        return self._out(self._F())

    def getSmallStrain(self):
        """½(F + Fᵀ) − I."""
        np = _np()
        F = self._F()
        return self._out(0.5 * (F + F.T) - np.eye(self._dim))

    def getLagrangianStrain(self):
        """Green–Lagrange strain ½(FᵀF − I)."""
        np = _np()
        F = self._F()
        return self._out(0.5 * (F.T @ F - np.eye(self._dim)))

    def getEulerianAlmansiStrain(self):
        """Euler–Almansi strain ½(I − F⁻ᵀF⁻¹)."""
        np = _np()
        Fi = np.linalg.inv(self._F())
        return self._out(0.5 * (np.eye(self._dim) - Fi.T @ Fi))

    def getRCauchyGreenDef(self):
        """Right Cauchy–Green tensor FᵀF."""
        F = self._F()
        return self._out(F.T @ F)

    def getLCauchyGreenDef(self):
        """Left Cauchy–Green tensor FFᵀ."""
        F = self._F()
        return self._out(F @ F.T)

    def _polar(self):
        np = _np()
        u, s, vt = np.linalg.svd(self._F())
        R = u @ vt
        U = vt.T @ np.diag(s) @ vt
        return R, U

    def getPolarDecOfDefGrad(self):
        """(R, U): F = R·U, R a rotation, U symmetric positive definite."""
        R, U = self._polar()
        return self._out(R), self._out(U)

    def getRotation(self):
        """R of the polar decomposition F = R·U."""
        return self._out(self._polar()[0])

    def getRightStretch(self):
        """U of F = R·U."""
        return self._out(self._polar()[1])

    def getLeftStretch(self):
        """V of F = V·R (V = R U Rᵀ)."""
        R, U = self._polar()
        return self._out(R @ U @ R.T)

    def __repr__(self):
        return f"<Cell {self._dim}D hSize={self.hSize!r}>"

    def __setattr__(self, name, value):
        if name != "_dim" and not hasattr(type(self), name):
            raise AttributeError(f"Cell has no attribute '{name}' (the cell's attributes: hSize, trsf, velGrad, "
                                 f"nextVelGrad, homoDeform, refSize, size, hSize0, volume)")
        object.__setattr__(self, name, value)
