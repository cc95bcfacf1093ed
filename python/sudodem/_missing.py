"""SudoDEM features that sudodem does not have yet.

A script that uses one gets :class:`NotYetAvailableError` (a ``NotImplementedError``) naming the
feature, at the line that uses it, instead of a ``NameError`` or ``ModuleNotFoundError``. Each
entry goes away when the capability lands (the README's compatibility table lists them).
"""

#: name users type -> (what it belongs to, the issue area that brings it)
FEATURES = {
    # laboratory tests in a box of walls
    "PolyCompressionEngine": "laboratory box tests (servo-controlled walls)",
    "Expander": "laboratory box tests (particle expansion)",
    "Disp2DPropLoadEngine": "laboratory box tests",
    "ServoPIDController": "kinematic engines",
    # contact laws
    # time stepping and output
    "GlobalStiffnessTimeStepper": "automatic time stepping (set O.dt; utils.PWaveTimeStep() estimates it)",
    "SnapshotEngine": "the interactive viewer (use sudodem.snapshot or VTKRecorder)",
    # 2D
}

#: modules users import -> what they belong to
MODULES = {
    "utilspost": "post-processing helpers (utilspost)",
}


class NotYetAvailableError(NotImplementedError):
    """A SudoDEM feature that sudodem does not have yet."""


def error(what, feature):
    """The exception for ``what`` (the name the script used), part of ``feature``."""
    return NotYetAvailableError(
        f"{what} is not yet available in sudodem ({feature}); the README's section 'SudoDEM "
        f"compatibility' lists what is there and what is planned")


class _MissingMeta(type):
    """Metaclass of the placeholders: reading a public attribute of the class raises too."""

    def __getattr__(cls, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        raise error(f"{cls.__name__}.{attr}", cls._feature)

    def __repr__(cls):
        return f"<{cls.__name__}: not yet available in sudodem ({cls._feature})>"


def placeholder(name, feature=None):
    """A class standing for a missing class or function: calling it (or reading an attribute of
    it) raises :class:`NotYetAvailableError` naming ``name``; ``isinstance(x, it)`` is False for
    everything, so scripts that only test shapes (``isinstance(b.shape, Superellipse)``) run."""
    feature = feature or FEATURES[name]

    def __new__(cls, *a, **kw):
        raise error(name, feature)

    return _MissingMeta(name, (), {"__new__": __new__, "_feature": feature, "__slots__": (),
                                   "__doc__": f"Not yet available in sudodem: {name} ({feature})."})


#: Names that only SudoDEM2D has (the 3D namespace leaves them out).
DIM2_ONLY = {n for n, f in FEATURES.items() if f in ("2D superellipses", "finite 2D walls")}
#: Names that only SudoDEM3D has (the 2D namespace leaves them out).
DIM3_ONLY = {n for n, f in FEATURES.items() if "membrane" in f or "Hertz" in f or "box tests" in f
             or n in ("PeriIsoCompressor",)}


def placeholders(dim):
    """A dict of placeholders for the missing names of the ``dim``-dimensional namespace."""
    skip = DIM2_ONLY if dim == 3 else DIM3_ONLY
    return {n: placeholder(n) for n in FEATURES if n not in skip}


def missing_module(modname, feature):
    """Raise, from a placeholder module's import, the error for module ``modname``."""
    raise error(f"import {modname}", feature)
