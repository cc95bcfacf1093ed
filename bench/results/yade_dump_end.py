# Helper (not a timing run): load the saved S1 bed, print the collider settings, run 200 + 3000
# steps like the timed protocol, and write the final sphere state in the format of
# s1_settled_state.txt (id x y z radius vx vy vz wx wy wz) for comparison with sudodem's DUMP.
#   cd /work/shared/bench && OUT=/tmp/yade_s1_end.txt yade -j1 -n -x /work/main/bench/results/yade_dump_end.py
import os, json
ROOT = os.environ.get('BENCH', os.getcwd())
OUT = os.environ.get('OUT', '/tmp/yade_s1_end.txt')
O.load(os.path.join(ROOT, 'data', 's1_settled.yade.gz'))
O.dt = 1e-5
c = O.engines[1]
print('COLLIDER', json.dumps({k: v for k, v in c.dict().items() if isinstance(v, (int, float, bool, str))}))
print('AT_LOAD interactions=%d real=%d' % (len(O.interactions), O.interactions.countReal()))
O.run(200, True)
print('AFTER_200 interactions=%d real=%d collider_runs=%d' % (len(O.interactions), O.interactions.countReal(), c.numAction))
O.run(3000, True)
print('AFTER_3200 interactions=%d real=%d collider_runs=%d' % (len(O.interactions), O.interactions.countReal(), c.numAction))
b = [x for x in O.bodies if isinstance(x.shape, Sphere)][0]
print('BOUND_HALF_WIDTH_MINUS_R', 0.5 * (b.bound.max[0] - b.bound.min[0]) - b.shape.radius)
with open(OUT, 'w') as f:
    f.write('# YADE S1 state at iter=%d time=%.10g\n# id x y z radius vx vy vz wx wy wz\n' % (O.iter, O.time))
    for b in O.bodies:
        if isinstance(b.shape, Sphere):
            s = b.state
            f.write('%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n' % (
                b.id - 5, s.pos[0], s.pos[1], s.pos[2], b.shape.radius, s.vel[0], s.vel[1], s.vel[2],
                s.angVel[0], s.angVel[1], s.angVel[2]))
print('wrote', OUT)
