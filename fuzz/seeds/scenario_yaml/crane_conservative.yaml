name: crane_conservative
model: ../models/forestry_crane.yaml
duration: 1.0
formulation: baumgarte
integrator: {method: dopri54, rtol: 1.0e-11, atol: 1.0e-11}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 2000, delta: 0.01}
initial:
  ydot: [0.3, 0.1, -0.05, 0.2]
