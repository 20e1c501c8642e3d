# Spatial RSSR crank-rocker with an anti-rotation tie rod; gravity along -z; SI units.
#
#   ground --R(th1, about world x)--> crank --S(e0..e3)--> coupler
#   ground --R(th4, about (0, 0.6, 0.8))--> rocker (a bell crank)
#   loop 1: coupler point B and rocker point B coincide       (ball joint at B, 3 eq.)
#   loop 2: tie rod C (coupler side arm) - D (rocker arm), fixed length 0.25 m (1 eq.)
#
# Crank: pivot O1 = (0, 0, 0), axis world x, arm O1-A = 0.08 m (along crank y).
# Coupler: ball joint at A (Euler parameters e0..e3, the rotation of the coupler
#   relative to the crank frame), tube A-B = 0.37 m along coupler x, side arm to C at
#   (0.25, 0.12, 0) in the coupler frame.
# Rocker: pivot O4 = (0.30, 0.10, 0.12), axis (0, 3, 4)/5, arm O4-B = 0.16 m along rocker
#   x (perpendicular to the axis), and a second arm of 0.14 m, at -160 deg about the axis
#   from the first, at -0.05 m along the axis (a shaft), ending in D.
# Without the tie rod the S-S coupler could spin freely about A-B (an idle freedom of
# the RSSR); the tie rod C-D removes it, so the mechanism has one degree of freedom.
# The crank turns fully (a crank-rocker: every coupler length 0.2745 < b < 0.4663
# allows it with this ground geometry); the rocker swings between th4 = 1.317 rad
# (at th1 = 0.12) and 2.073 rad (at th1 = 3.31). After one crank turn the Euler
# parameters come back as -e (the same rotation: the coupler turned once relative to
# the crank).
#
# Coordinates (q order): th1 (crank angle, input), e0, e1, e2, e3 (ball joint at A,
# passive), th4 (rocker angle, passive).
# Phi rows: coincident B (3), tie rod (1), Euler normalisation of ball_A (1) = 5.
# k = 6 coordinates, n = 1 input (th1), m = 1 output (rocker rotation about its axis),
# k - n = 5 constraint equations, n - m = 0 self-motion coordinates.
#
# q0 (th1 = pi/2) was computed with 30-digit arithmetic (Newton on Phi with th1 held)
# and is pasted with 20 significant digits, so |Phi(q0)| is at round-off level.
# Lambda_q is singular at the two rocker extremes (d th4 / d th1 = 0), at
# th1 ~ 0.12 and th1 ~ 3.31; Omega_q stays regular over the whole turn (min singular
# value ~0.05).
name: spatial_loop

parameters:
  a: 0.08                  # crank O1-A
  b: 0.37                  # coupler A-B
  c: 0.16                  # rocker O4-B
  L_tie: 0.25              # tie rod C-D
  h_D: -0.05               # rocker second arm: offset along the rocker axis
  r_D: 0.14                #   arm length
  beta_D: "-160*pi/180"    #   angle about the rocker axis from the arm O4-B

gravity: [0, 0, -9.81]

ground:
  points:
    O1: [0, 0, 0]
    O4: [0.30, 0.10, 0.12]
  geometry:
    - {shape: cylinder, radius: 0.03, length: 0.06, origin: {rpy: [0, "pi/2", 0]}}          # crank bearing, along x
    - {shape: cylinder, radius: 0.03, length: 0.06, origin: {xyz: [0.30, 0.10, 0.12], rpy: ["-atan2(3, 4)", 0, 0]}}  # rocker bearing, along (0, 3, 4)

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
    # tube A-B (0.9 kg) plus side arm to C (0.2 kg): products of inertia from the arm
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
      # D = h_D u + r_D (cos(beta_D) x + sin(beta_D) (u x x)), u = (0, 0.6, 0.8), u x x = (0, 0.8, -0.6)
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
  # Ball joint at B, cut open: Phi = r_B(coupler) - r_B(rocker) (x, y, z).
  - {name: ball_B, type: coincident, a: {body: coupler, point: B}, b: {body: rocker, point: B}}
  # Tie rod: Phi = 1/2 (|r_C - r_D|^2 - L_tie^2).
  - {name: tie_rod, type: distance, a: {body: coupler, point: C}, b: {body: rocker, point: D}, length: L_tie}

coordinates: [th1, e0, e1, e2, e3, th4]

inputs: [th1]

outputs:
  # Rocker angle about its own axis (equal to th4 here: the reference direction
  # chosen for this axis is world x, the direction of O4-B at th4 = 0).
  - {name: rocker_angle, rotation: {body: rocker, axis: [0, 3, 4]}}

# The coupler tube must not touch the crank bearing.
proximity:
  - {a: coupler, b: ground, margin: 0.01}
