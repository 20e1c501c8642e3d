name: spatial_loop
parameters:
  a: 0.08
  b: 0.37
  c: 0.16
  L_tie: 0.25
  h_D: -0.05
  r_D: 0.14
  beta_D: "-160*pi/180"
gravity: [0, 0, -9.81]
ground:
  points:
    O1: [0, 0, 0]
    O4: [0.30, 0.10, 0.12]
  geometry:
    - {shape: cylinder, radius: 0.03, length: 0.06, origin: {rpy: [0, "pi/2", 0]}}
    - {shape: cylinder, radius: 0.03, length: 0.06, origin: {xyz: [0.30, 0.10, 0.12], rpy: ["-atan2(3, 4)", 0, 0]}}
bodies:
  - name: crank
    mass: 0.5
    com: [0, 0.028, 0]
    inertia: {principal: [3.97267e-4, 6.02e-5, 4.02267e-4]}
    points: {A: [0, a, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [0, a, 0], radius: 0.012}
  - name: coupler
    mass: 1.1
    com: [0.196818, 0.0109091, 0]
    inertia:
      matrix:
        - [ 8.97091e-4, -6.38182e-4, 0]
        - [-6.38182e-4,  1.09977e-2, 0]
        - [ 0,           0,          1.18236e-2]
    points:
      B: [b, 0, 0]
      C: [0.25, 0.12, 0]
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [b, 0, 0], radius: 0.012}
      - {shape: capsule, from: [0.25, 0, 0], to: [0.25, 0.12, 0], radius: 0.008}
  - name: rocker
    mass: 0.85
    com: [0.0144311, -0.018407, -0.0104595]
    inertia:
      matrix:
        - [ 7.44652e-4, -1.31981e-3, -5.41130e-4]
        - [-1.31981e-3,  5.18657e-3, -2.28824e-4]
        - [-5.41130e-4, -2.28824e-4,  5.51079e-3]
    points:
      B: [c, 0, 0]
      D: ["r_D*cos(beta_D)", "0.6*h_D + 0.8*r_D*sin(beta_D)", "0.8*h_D - 0.6*r_D*sin(beta_D)"]
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [c, 0, 0], radius: 0.012}
      - {shape: capsule, from: [0, 0.018, 0.024], to: [0, "0.6*h_D", "0.8*h_D"], radius: 0.015}
joints:
  - name: crank_pivot
    type: revolute
    parent: ground
    child: crank
    axis: [1, 0, 0]
    coordinate: th1
    initial: "pi/2"
  - name: ball_A
    type: spherical
    parent: crank
    child: coupler
    origin: {xyz: [0, a, 0]}
    coordinates: [e0, e1, e2, e3]
    initial: [0.41083296782213063674, 0.84749870752963973059, 0.07055672906709648274, -0.32860913144555598629]
  - name: rocker_pivot
    type: revolute
    parent: ground
    child: rocker
    origin: {xyz: [0.30, 0.10, 0.12]}
    axis: [0, 3, 4]
    coordinate: th4
    initial: 1.6558490709822628598
constraints:
  - {name: ball_B, type: coincident, a: {body: coupler, point: B}, b: {body: rocker, point: B}}
  - {name: tie_rod, type: distance, a: {body: coupler, point: C}, b: {body: rocker, point: D}, length: L_tie}
coordinates: [th1, e0, e1, e2, e3, th4]
inputs: [th1]
outputs:
  - {name: rocker_angle, rotation: {body: rocker, axis: [0, 3, 4]}}
proximity:
  - {a: coupler, b: ground, margin: 0.01}
