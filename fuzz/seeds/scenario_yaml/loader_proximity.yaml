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
