name: excavator_free_fall
model: ../models/excavator.yaml
duration: 3.0
formulation: baumgarte
integrator: {method: dopri54, rtol: 1.0e-9, atol: 1.0e-9}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 1.0e4, delta: 0.01}
  - {type: kinetic_damping, c: 10}
