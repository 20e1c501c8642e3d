name: s
model: ../fuzz/seeds/model_yaml/slider_crank.yaml
duration: 0.5
integrator: {method: rk4, dt: 1.0e-3}
record: {dt: 0.01}
forces:
  - {type: kinetic_damping, c: 1}
  - {type: input, input: th, value: "2*sin(3*t)"}
