name: loader_free_fall
model: ../models/material_loader.yaml
duration: 3.0
formulation: baumgarte
integrator: {method: rk4, dt: 1.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 100, delta: 0.01}
  - {type: kinetic_damping, c: 10}
