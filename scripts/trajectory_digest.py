"""Run a scene script and print a SHA-256 digest of every body's position, orientation, velocity
and angular velocity (bit-exact), to check that a refactoring leaves trajectories unchanged.

    python scripts/trajectory_digest.py bench/s1_spheres.py [script args]

Use small step counts through the scripts' own environment variables, e.g.
``NSTEPS=300 WARMUP=50`` (S1), ``SETTLE=2000 STEPS=200`` (P1), ``RELAX=300 WARMUP=100 STEPS=100`` (S2).
"""
import hashlib
import struct
import sys

from sudodem.launcher import script_namespace

path = sys.argv[1]
sys.argv = sys.argv[1:]
ns = script_namespace(3)
ns["__file__"] = path
ns["__name__"] = "__main__"
with open(path) as f:
    exec(compile(f.read(), path, "exec"), ns)
O = ns["O"]
O.wait()
h = hashlib.sha256()
for b in O.bodies:
    s = b.state
    vals = list(s.pos) + list(s.vel) + list(s.angVel)
    q = s.ori
    vals += [q[0], q[1], q[2], q[3]]
    h.update(struct.pack(f"{len(vals)}d", *vals))
print("DIGEST", path, O.iter, h.hexdigest())
