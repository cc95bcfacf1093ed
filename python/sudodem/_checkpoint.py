"""The Python side's part of a checkpoint (``O.save``/``O.load``): the state of the random
generator behind ``rotate=True`` and random polyhedra. Stored as JSON inside the binary file."""
import json

FORMAT = 1


def extra_state():
    """Bytes of the Python-side state to store with the scene."""
    from . import _superquadrics_utils as squ
    version, internal, gauss = squ._rng.getstate()
    return json.dumps({"format": FORMAT, "rng": [version, list(internal), gauss]}).encode()


def restore_extra(data):
    """Restore what :func:`extra_state` stored (nothing for an empty section)."""
    if not data:
        return
    d = json.loads(bytes(data).decode())
    if d.get("format", 0) > FORMAT:
        raise ValueError(f"checkpoint's Python section has format {d.get('format')}, newer than this sudodem reads ({FORMAT})")
    from . import _superquadrics_utils as squ
    version, internal, gauss = d["rng"]
    squ._rng.setstate((version, tuple(internal), gauss))
