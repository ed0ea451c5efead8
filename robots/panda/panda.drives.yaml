# The Panda's joint drives in maintbot's cell (sim/arm_drives.hpp, docs/sim.md): the PI-PI
# cascade's velocity-loop bandwidth, from which each joint's gains follow with its inertia, and
# the ramp of commanded joint velocities. These are the values the Panda's figures in README were
# measured with (the cell's defaults); Franka's own drives are torque-controlled at 1 kHz and do
# not publish cascade gains. Per-joint gains may be given instead under `gains:`.
velocity_bandwidth: 80     # rad/s
max_acceleration: 10       # rad/s^2 (Franka allows 7.5-20 rad/s^2 per joint)
