# Runs the shipped examples/listing1.py (the paper's Listing 1, last line made batch) in this
# script's namespace, then reports the final state for tests/python/test_listing1.py.
import os

_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "examples", "listing1.py")
exec(compile(open(_path).read(), _path, "exec"), globals())
b = O.bodies[0]
print("FINAL_Z", repr(b.state.pos[2]), "MASS", repr(b.state.mass), "SPEED", repr(b.state.vel.norm()), "ITER", O.iter)
