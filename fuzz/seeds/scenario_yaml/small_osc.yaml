name: p
model: ../fuzz/seeds/model_yaml/planar_3r.yaml
duration: 1
integrator: {method: dopri54, rtol: 1.0e-6, atol: 1.0e-8}
forces:
  - {type: joint_limits, stiffness: 10, delta: 0.01}
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  reference:
    type: cubic_spline
    times: [0, 1]
    values:
      - [0.8, 0.6]
      - [0.7, 0.5]
  self_motion:
    gains: {kp: 10, kd: 5}
    terms:
      - [{amplitude: 0.1, period: 1}]
