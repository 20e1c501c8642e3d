# The forestry crane (models/forestry_crane.yaml) falling freely from q0 under
# gravity, no actuator forces, stopped by its stroke limits (K = 2 kN, delta =
# 1 cm) and the structural damping -10 M qdot, 3 s.
name: crane_free_fall
model: ../models/forestry_crane.yaml
duration: 3.0
formulation: baumgarte        # or input_space, operational_space (--formulation)
integrator: {method: dopri54, rtol: 1.0e-9, atol: 1.0e-9}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 2000, delta: 0.01}
  - {type: kinetic_damping, c: 10}
