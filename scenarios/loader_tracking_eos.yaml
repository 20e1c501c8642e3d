# Scenario 3 of docs/material_loader.md under extended operational space control (paper §5.2.2).
# The bucket pivot B2 and bucket angle q7 follow z_d(t) through the waypoints
# (C2 cubic spline, zero end velocities); structural limits act in the plant;
# controller gains 100/20, joint-limit avoidance and the -10 M qdot term as in the paper.
name: loader_tracking_eos
model: ../models/material_loader.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 2.0e-4}
record: {dt: 0.008}          # 1000 samples over 8 s (the paper's sample-entropy series)
forces:
  - {type: joint_limits, stiffness: 100, delta: 0.01}    # structural limits (plant)
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: {c: 10, form: paper}   # the paper's law as printed (§5.2)
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 2, 4, 6, 8]
    values:                  # x_B2, y_B2, q7
      - [2.5, 2.0, 0.0]
      - [3.1, 1.6, 0.3]
      - [2.9, 0.9, 0.5]
      - [2.2, 1.3, -0.2]
      - [2.5, 2.0, 0.0]
