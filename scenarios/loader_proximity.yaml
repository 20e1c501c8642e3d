# The proximity limit of the loader model ("the bucket must not come within 5 cm of
# the carriage", `proximity:` in models/material_loader.yaml) acting in the plant.
# Constant actuator forces push the lift up (q2), retract the lift cylinder (q3)
# and the stick (q5),
# so the boom swings down towards vertical over the carriage; structural limits and
# the dissipative force -10 M qdot act as in the free fall. The repulsive force of
# the proximity pair, along the contact normal at the witness points and mapped
# through the point Jacobians, holds the bucket off the carriage. Without the
# `proximity` element the bucket swings into the carriage
# (tests/scenarios.rs checks both with compound::geometry::check_collisions).
name: loader_proximity
model: ../models/material_loader.yaml
duration: 3.0
formulation: baumgarte
integrator: {method: rk4, dt: 1.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 100, delta: 0.01}
  - {type: kinetic_damping, c: 10}
  - {type: input, input: q2, value: 1200}
  - {type: input, input: q3, value: -300}
  - {type: input, input: q5, value: -300}
  - {type: proximity}
