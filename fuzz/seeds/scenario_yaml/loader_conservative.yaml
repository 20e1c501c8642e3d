name: loader_conservative
model: ../models/material_loader.yaml
duration: 0.5
formulation: baumgarte
integrator: {method: dopri54, rtol: 1.0e-10, atol: 1.0e-10}
record: {dt: 0.005}
initial:
  ydot: [0.3, 0.5, -0.4, 0.2, 0.1]
