"""``utils.spheres``: many spheres in one call (the bulk constructor for large scenes) — the same
bodies as a loop of ``utils.sphere`` (positions, radii, masses, inertia, material, mask), ids
returned as an array, one error naming the row for bad input with nothing added."""
import numpy as np
import pytest

from sudodem import O, utils, FrictMat


def test_bulk_spheres_equal_a_loop_of_sphere():
    m = FrictMat(young=1e7, density=2600.0)
    O.materials.append(m)
    c = np.array([[0.0, 0.0, 0.1], [0.1, 0.2, 0.3], [-1.0, 2.0, 5.0]])
    r = np.array([0.01, 0.02, 0.005])
    ids = utils.spheres(c, r, material=m, mask=3)
    assert list(ids) == [0, 1, 2] and ids.dtype == np.int64
    for k in range(3):
        ref = utils.sphere(tuple(c[k]), r[k], material=m)
        b = O.bodies[int(ids[k])]
        assert list(b.state.pos) == list(c[k]) and b.shape.radius == r[k]
        assert b.state.mass == ref.state.mass and list(b.state.inertia) == list(ref.state.inertia)
        assert b.mask == 3 and b.dynamic and b.material is O.materials[0]
    more = utils.spheres([[1.0, 1.0, 1.0], [2.0, 2.0, 2.0]], 0.1, material=m, fixed=True)
    assert list(more) == [3, 4] and not O.bodies[4].dynamic and len(O.bodies) == 5


def test_bad_rows_are_named_and_nothing_is_added():
    m = FrictMat(young=1e7, density=2600.0)
    O.materials.append(m)
    with pytest.raises(ValueError, match=r"radii\[1\]"):
        utils.spheres([[0, 0, 0], [1, 1, 1]], [0.1, -0.1], material=m)
    with pytest.raises(ValueError, match=r"centers\[0\]"):
        utils.spheres([[np.nan, 0, 0]], 0.1, material=m)
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        utils.spheres([[0, 0]], 0.1, material=m)
    with pytest.raises(ValueError, match="2 values for 1 centers"):
        utils.spheres([[0, 0, 0]], [0.1, 0.2], material=m)
    assert len(O.bodies) == 0
