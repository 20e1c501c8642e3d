# Scenario 2 of docs/material_loader.md (paper §5.1): free fall.
# Gravity, the structural limits (exponential springs K = 100 N, delta = 0.01),
# the dissipative force -10 M qdot, start at rest at q0, 3 s, no actuator forces.
name: loader_free_fall
model: ../models/material_loader.yaml
duration: 3.0
formulation: baumgarte        # or input_space, operational_space (--formulation)
integrator: {method: rk4, dt: 1.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 100, delta: 0.01}
  - {type: kinetic_damping, c: 10}
