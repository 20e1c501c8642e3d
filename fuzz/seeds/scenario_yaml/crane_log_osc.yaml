name: crane_log_osc
model: ../models/forestry_crane.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 5.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 2000, delta: 0.01}
controller:
  type: traditional_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: 10
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 2, 4, 6, 8]
    values:
      - [4.567838, 0.0, 1.797049]
      - [5.3, 1.0, 1.2]
      - [5.5, 1.0, 2.8]
      - [3.0, -2.5, 2.6]
      - [2.5, -3.0, 1.8]
