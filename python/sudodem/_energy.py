"""``O.energy``: a snapshot of the scene's energies, used like YADE's EnergyTracker."""


class EnergyTracker:
    """Energies of the scene at the time ``O.energy`` was read: ``keys()``, ``items()``,
    ``values()``, ``total()``, ``[name]``, ``clear()`` (zero the dissipations of the scene).

    ``kinTrans``, ``kinRot`` (kinetic), ``gravPotential`` (−Σ m g·x), ``elastPotential`` (contact
    springs) are functions of the state; ``plastDissip`` (Coulomb sliding), ``viscDamp`` (viscous
    contact damping) and ``nonviscDamp`` (local damping of the integrator) are what was dissipated
    since ``O.trackEnergy = True`` (or the last ``clear()``). Their sum, ``total()``, is conserved.
    """

    def __init__(self, items, dim=3):
        self._d = dict(items)
        self._dim = dim

    def keys(self):
        return list(self._d.keys())

    def values(self):
        return list(self._d.values())

    def items(self):
        return list(self._d.items())

    def total(self):
        return sum(self._d.values())

    def __getitem__(self, name):
        try:
            return self._d[name]
        except KeyError:
            raise KeyError(f"no energy named {name!r} (known: {', '.join(self._d)})") from None

    def __contains__(self, name):
        return name in self._d

    def __iter__(self):
        return iter(self._d)

    def __len__(self):
        return len(self._d)

    def clear(self):
        from . import _core
        _core.Omega(self._dim)._clear_energy()
        for k in ("plastDissip", "viscDamp", "nonviscDamp", "velGradWork", "surfLoadWork"):
            if k in self._d:
                self._d[k] = 0.0

    def __repr__(self):
        return "EnergyTracker(" + ", ".join(f"{k}={v:.6g}" for k, v in self._d.items()) + ")"
