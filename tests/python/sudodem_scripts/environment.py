# What SudoDEM's environment gives scripts beyond the classes (our own script): modules used
# without import, sudodem.qt settings, display attributes, dict()/updateAttrs(), O's bookkeeping
# methods, and the errors of features still to come. Writes what it saw to results.json; the
# assertions are in tests/python/test_sudodem_scripts.py.
import json
res = {}
res["modules"] = [math.atan(1.0) * 4, type(random.random()).__name__, numpy.__name__, doctest.__name__,
                  geom.__name__, sudodem.__name__, utils.__name__]
res["from_math"] = [pi, sqrt(4.0)]

mat = SuperquadricsMat(label="sq", Kn=1e5, Ks=7e4, frictionAngle=atan(0.3), density=2650)
O.materials.append(mat)
O.bodies.append(utils.wall(0, axis=2, sense=1, material=mat))
for k in range(3):
    b = NewSuperquadrics2(0.01, 0.008, 0.006, 1.0, 1.0, mat, False, False)
    b.state.pos = (0.03 * k, 0, 0.006 - 5e-7)
    O.bodies.append(b)
s = sphere((0, 0.05, 0.01 - 1e-6), 0.01, material=mat, color=(0.2, 0.4, 0.6))
O.bodies.append(s)
colors = [tuple(b.shape.color) for b in O.bodies]
res["colors_distinct"] = len(set(colors))
res["colors_in_unit_cube"] = all(0 <= c <= 1 for col in colors for c in col)
res["sphere_color"] = list(O.bodies[-1].shape.color)
O.bodies[1].shape.wire = True
O.bodies[1].shape.highlight = True
res["wire"] = [O.bodies[1].shape.wire, O.bodies[1].shape.highlight, O.bodies[2].shape.wire]
sudodem.qt.Gl1_Superquadrics.slices = 12
sudodem.qt.Gl1_Wall.div = 0
res["qt"] = [sudodem.qt.Gl1_Superquadrics.slices, sudodem.qt.Gl1_Wall.div]
try:
    sudodem.qt.Gl1_Wall.dvi = 3
    res["qt_typo"] = "accepted"
except AttributeError as e:
    res["qt_typo"] = str(e)
v = sudodem.qt.View()
res["view"] = type(v).__name__

d = O.bodies[1].shape.dict()
res["shape_dict_keys"] = sorted(k for k in d if k in ("rx", "ry", "rz", "eps1", "eps2", "color", "wire"))
mat.updateAttrs({"Kn": 2e5, "frictionAngle": atan(0.4)})
res["mat_after_update"] = [mat.Kn, mat.frictionAngle]
res["body_dict_has"] = sorted(k for k in O.bodies[1].dict() if k in ("id", "state", "shape", "mask", "dynamic"))
res["clump"] = [O.bodies[1].isClump, O.bodies[1].isClumpMember, O.bodies[1].clumpId, O.bodies[1].isStandalone]

newton = NewtonIntegrator(damping=0.3, gravity=(0, 0, -9.81), label="newton", isSuperquadrics=1)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Superquadrics_Aabb(), Bo1_Wall_Aabb(), Bo1_Sphere_Aabb()], verletDist=0.001),
    InteractionLoop([Ig2_Wall_Superquadrics_SuperquadricsGeom(), Ig2_Superquadrics_Superquadrics_SuperquadricsGeom(),
                     Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_SuperquadricsMat_SuperquadricsMat_SuperquadricsPhys()], [SuperquadricsLaw()]),
    newton,
    PyRunner(command='pass', iterPeriod=100, label='runner'),
]
O.dt = 1e-5
res["labeled"] = [O.labeledEngine("newton") is not None, type(O.labeledEngine("runner")).__name__]
O.stopAtTime = 0.01
O.run()
O.wait()
res["stopped_at_time"] = [O.iter, O.time]
O.stopAtTime = 0
res["dead"] = [e.dead for e in O.engines]
res["real"] = O.interactions.countReal()
i = O.bodies[1].intrs()[0]
res["intr"] = [i.isReal, list(i.geom.normal), i.phys.tangensOfFrictionAngle]
i.phys.tangensOfFrictionAngle = 0.7
res["intr_set"] = O.interactions[i.id1, i.id2].phys.tangensOfFrictionAngle
utils.setContactFriction(atan(0.2))
res["after_setContactFriction"] = sorted({round(k.phys.tangensOfFrictionAngle, 12) for k in O.interactions})
utils.calm()
res["after_calm"] = max(b.state.vel.norm() for b in O.bodies)
O.saveTmp("a")
O.saveTmp("b")
res["lsTmp"] = O.lsTmp()
O.tmpToFile("from_tmp.sudodem", "b")
O.resetTime()
res["after_resetTime"] = [O.iter, O.time]
O.load("from_tmp.sudodem")
res["after_load"] = O.iter

missing = {}
def attempt(name, f):
    try:
        f()
        missing[name] = None
    except NotImplementedError as e:
        missing[name] = [type(e).__name__, str(e)]
    except Exception as e:
        missing[name] = ["other: " + type(e).__name__, str(e)]
attempt("FlexCompressionEngine", lambda: FlexCompressionEngine(goalr=1e5, goalz=1e5))
attempt("peri3d", lambda: Peri3dController(goal=(-1e5, -1e5, -1e5, 0, 0, 0)))
attempt("appendClumped", lambda: O.bodies.appendClumped([sphere((0, 0, 1), 0.1), sphere((0, 0, 1.1), 0.1)]))
attempt("fem", lambda: __import__("sudodem._fem_utils"))
attempt("hertz", lambda: SuperquadricsMat2(G=29e9, nu=0.15))
res["missing"] = missing
res["isinstance_missing"] = isinstance(O.bodies[1].shape, Cell)
try:
    NewtonIntegrator(gravity=(0, -9.81))
    O.engines = [NewtonIntegrator(gravity=(0, -9.81))]
    res["gravity_2_in_3d"] = "accepted"
except ValueError as e:
    res["gravity_2_in_3d"] = str(e)
try:
    O.load("sudodem_style.xml.bz2")
except ValueError as e:
    res["foreign_load"] = str(e)
json.dump(res, open("results.json", "w"))
