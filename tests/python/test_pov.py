"""POV-Ray export: every shape is written (spheres, superellipsoids, poly-superellipsoids through
the Listing 2 macros, GJK particles, facets, walls), and when povray is installed the snapshot is a
real picture (a PNG of the requested size with the particles in view)."""
import os
import re
import shutil
import struct

import numpy as np
import pytest

import sudodem
from sudodem import (O, utils, NewSuperquadrics2, NewPolySuperellipsoid, GJKCuboid, GJKCone, GJKCylinder,
                     GJKPolyhedron, PolySuperellipsoidMat)


def scene():
    m = PolySuperellipsoidMat(Kn=1e5, Ks=7e4, density=2650)
    O.materials.append(m)
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=m))
    O.bodies.append(utils.facet([(-0.3, -0.3, 0), (0.3, -0.3, 0), (0, 0.3, 0.05)], material=m))
    O.bodies.append(utils.sphere((0.0, 0.0, 0.05), 0.05, material=m))
    for k, b in enumerate([NewSuperquadrics2(0.06, 0.04, 0.03, 0.5, 1.2, m, True),
                           NewPolySuperellipsoid([0.6, 1.3], [0.06, 0.03, 0.05, 0.04, 0.03, 0.05], m, True, False),
                           GJKCuboid([0.03, 0.04, 0.02], 0.002, m, True), GJKCone(0.03, 0.06, 0.002, m, True),
                           GJKCylinder(0.03, 0.06, 0.002, m, True), GJKPolyhedron([], [0.05] * 3, 0.002, m, True)]):
        b.state.pos = (-0.2 + 0.08 * k, 0.05 * (k % 2), 0.08)
        O.bodies.append(b)


def test_export_writes_every_shape(tmp_path):
    scene()
    f = tmp_path / "scene.pov"
    n = sudodem.pov.export(str(f))
    assert n == len(O.bodies)
    text = f.read_text()
    assert "#macro polySuperEllipsoid" in text and "#macro octantSuper" in text
    count = lambda pat: len(re.findall(pat, text, re.M))
    assert count(r"^sphere \{") == 1
    assert count(r"^superellipsoid \{ <0.5, 1.2>") == 1
    assert count(r"^object \{ polySuperEllipsoid\(0.6, 1.3, 0.06, 0.03, 0.05, 0.04, 0.03, 0.05\)") == 1
    assert count(r"^cone \{") == 1 and count(r"^cylinder \{") == 1
    assert count(r"^mesh \{") == 1 and count(r"^triangle \{") == 1 and count(r"^box \{") == 2  # cuboid + floor
    poly = O.bodies[len(O.bodies) - 1].shape
    assert text.count("triangle {") == 1 + len(poly.m_faces)


@pytest.mark.skipif(shutil.which("povray") is None, reason="povray is not installed")
def test_snapshot_renders_a_png(tmp_path):
    scene()
    p = str(tmp_path / "shot.png")
    sudodem.snapshot(p, width=320, height=240)
    data = open(p, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    w, h = struct.unpack(">II", data[16:24])
    assert (w, h) == (320, 240)
    assert len(data) > 10_000  # a blank white frame compresses to ~1 kB


def test_snapshot_without_povray_says_how_to_install(monkeypatch, tmp_path):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    with pytest.raises(RuntimeError, match="apt-get install povray"):
        sudodem.snapshot(str(tmp_path / "x.png"))


def test_periodic_scene_is_drawn_wrapped_into_its_cell(tmp_path):
    O.reset()
    O.periodic = True
    O.cell.hSize = sudodem.Matrix3(1, 0.3, 0, 0, 1, 0, 0, 0, 1)     # a sheared cell
    O.bodies.append(utils.sphere((0.5, 0.5, 0.5), 0.05))           # inside
    O.bodies.append(utils.sphere((2.7, -0.4, 1.2), 0.05))          # outside: drawn at its image
    f = tmp_path / "peri.pov"
    assert sudodem.pov.export(str(f)) == 2
    text = f.read_text()
    assert len(re.findall(r"^cylinder \{", text, re.M)) == 12      # the cell's edges
    assert "<1.3, 1, 0>" in text                                   # the corner H·(1, 1, 0)
    m = re.findall(r"^object \{ sphere \{ <([^>]*)>, .*\} translate <([^>]*)> \}$", text, re.M)
    assert len(m) == 1
    p = [float(x) for x in m[0][0].split(",")]
    d = [float(x) for x in m[0][1].split(",")]
    w = [p[k] + d[k] for k in range(3)]
    assert w == pytest.approx(list(O.cell.wrapPt((2.7, -0.4, 1.2))), abs=1e-8)
    h = [[O.cell.hSize[i, j] for j in range(3)] for i in range(3)]
    red = np.linalg.solve(np.array(h), np.array(w))                 # inside the cell

    assert np.all(red >= 0) and np.all(red < 1)
