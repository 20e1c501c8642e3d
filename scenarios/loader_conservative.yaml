# Scenario 1 of docs/material_loader.md: the conservative check.
# Gravity only (no limits, no damping), start at q0 with input velocity
# ydot(0) = (0.3, 0.5, -0.4, 0.2, 0.1); q4dot, q7dot follow from the constraints.
# Total energy T + V must stay constant.
name: loader_conservative
model: ../models/material_loader.yaml
duration: 0.5
formulation: baumgarte        # or input_space, operational_space (--formulation)
integrator: {method: dopri54, rtol: 1.0e-10, atol: 1.0e-10}
record: {dt: 0.005}
initial:
  ydot: [0.3, 0.5, -0.4, 0.2, 0.1]
