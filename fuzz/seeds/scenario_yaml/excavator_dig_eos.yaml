name: excavator_dig_eos
model: ../models/excavator_tip.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 5.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 1.0e4, delta: 0.01}
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: 10
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 2, 4, 6, 8]
    values:
      - [4.533735309980, 0.0, 1.492101473142]
      - [5.3, 0.0, 0.5]
      - [4.2, 0.0, 0.45]
      - [3.4, 1.6, 2.2]
      - [2.5, 3.3, 2.4]
