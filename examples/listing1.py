# Listing 1 of the SudoDEM paper, unchanged but for its last line (batch run).
# Run: sudodem -x examples/listing1.py
from sudodem import utils # module utils has some auxiliary functions
# define and append a material into the simulation
mat = RolFrictMat(Kn=1e8,Ks=7e7,frictionAngle=0,density=2650)
O.materials.append(mat)
# add a sphere and an infinite plane (the ground) into the simulation
O.bodies.append(sphere((0,0,10.0),1.0,material = mat))
O.bodies.append(utils.wall(0,axis=2,sense=1,material = mat))
# define the engines that will be executed at each time step
O.engines=[
ForceResetter(), # reset the force container
# broad phase of contact detection by AABBs.
InsertionSortCollider([Bo1_Sphere_Aabb(),Bo1_Wall_Aabb()]),
# narrow phase of contact detection
InteractionLoop( # loop all potentially contacting pairs of particles
[Ig2_Wall_Sphere_ScGeom()], # contact geometric info
[Ip2_RolFrictMat_RolFrictMat_RolFrictPhys()], # contact physical info
[RollingResistanceLaw(use_rolling_resistance=False)] # contact force
),
# Integration of particle motion
NewtonIntegrator(damping = 0.1,gravity=(0.,0.0,-9.8))
]
O.dt = 1e-5 # set a time step
O.run(3000000, True)
