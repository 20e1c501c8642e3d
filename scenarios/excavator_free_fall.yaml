# The 20 t excavator (models/excavator.yaml) falling freely from q0 under gravity,
# no actuator forces, stopped by its cylinders' stroke limits (exponential
# springs: K = 10 kN, delta = 1 cm, a few cm of penetration hold the boom's
# weight) and the structural damping -10 M qdot, 3 s.
name: excavator_free_fall
model: ../models/excavator.yaml
duration: 3.0
formulation: baumgarte        # or input_space, operational_space (--formulation)
integrator: {method: dopri54, rtol: 1.0e-9, atol: 1.0e-9}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 1.0e4, delta: 0.01}
  - {type: kinetic_damping, c: 10}
