name: loader_selfmotion_eos
model: ../models/material_loader.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 2.0e-4}
record: {dt: 0.008}
forces:
  - {type: joint_limits, stiffness: 100, delta: 0.01}
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: {c: 10, form: paper}
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 2, 4, 6, 8]
    values:
      - [2.5, 2.0, 0.0]
      - [3.1, 1.6, 0.3]
      - [2.9, 0.9, 0.5]
      - [2.2, 1.3, -0.2]
      - [2.5, 2.0, 0.0]
  self_motion:
    gains: {kp: 100, kd: 20}
    terms:
      - [{amplitude: 0.15, period: 4}]
      - [{amplitude: 0.10, period: 8}]
