"""Results do not depend on the number of worker threads: the same ~1600-sphere falling scene
run with 1 and 2 threads gives bit-identical positions (DESIGN.md: deterministic force
assembly). Each check runs in a fresh process (the thread pool is process-wide)."""
import re
import sys
import textwrap

import numpy as np
import pytest

from conftest import DATA, run_subprocess, script_path

NSTEPS = 2000


def test_same_process_one_then_two_threads(tmp_path):
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(DATA)!r})
        import numpy as np
        from sudodem import O, setNumThreads
        import falling_spheres as fs
        out = {{}}
        for label, nt in (("a1", 1), ("b2", 2), ("c2", 2), ("d1", 1)):
            setNumThreads(nt)
            fs.build()
            assert O.numThreads == nt
            O.run({NSTEPS}, True)
            out[label] = O.bodies.positions()
            print("RUN", label, O.numThreads, len(O.bodies), O.iter, O.interactions.countReal())
        np.savez({str(tmp_path / "pos.npz")!r}, **out)
    """)
    p = run_subprocess([sys.executable, "-c", code], timeout=120)
    assert p.returncode == 0, p.stderr
    runs = re.findall(r"RUN (\w+) (\d+) (\d+) (\d+) (\d+)", p.stdout)
    assert [(r[0], int(r[1])) for r in runs] == [("a1", 1), ("b2", 2), ("c2", 2), ("d1", 1)]
    n_bodies = int(runs[0][2])
    assert n_bodies > 1500
    # the scene is really a contact problem (else the test would prove little)
    assert all(int(r[4]) > 500 for r in runs)
    pos = np.load(tmp_path / "pos.npz")
    a1 = pos["a1"]
    assert a1.shape == (n_bodies, 3)
    assert np.all(np.isfinite(a1))
    # the spheres did move (fell by gravity)
    assert a1[: n_bodies - 5, 2].mean() < 0.12
    for other in ("b2", "c2", "d1"):
        assert np.array_equal(a1, pos[other]), f"{other} differs from a1: max |dx| = {np.abs(a1 - pos[other]).max()}"


def test_launcher_j1_and_j2_bit_identical(tmp_path):
    exe = script_path("sudodem")
    res = {}
    for nt in (1, 2):
        out = tmp_path / f"pos{nt}.npy"
        p = run_subprocess([exe, f"-j{nt}", "-x", str(DATA / "falling_spheres.py"), str(NSTEPS), str(out)], timeout=120)
        assert p.returncode == 0, p.stderr
        m = re.search(r"DONE (\d+) (\d+) (\d+) (\d+)", p.stdout)
        assert m and int(m.group(1)) == nt and int(m.group(3)) == NSTEPS, p.stdout
        res[nt] = np.load(out)
    assert res[1].shape[0] > 1500
    assert np.array_equal(res[1], res[2]), f"max |dx| = {np.abs(res[1] - res[2]).max()}"
