# Planar offset slider-crank (single-cylinder compressor/engine proportions) in the
# x-y plane; gravity along -y; SI units.
#
#            A o
#             / \  connecting rod A-B (l = 0.35 m)
#   crank r  /   \
#   (0.10 m)/     \  B
#       O o        o[slider]----> x     slider pin B moves on the line y = e (e = 0.02 m)
#
# Crank pivot O at the world origin, crank O-A (r = 0.10 m), rod A-B (l = 0.35 m),
# slider (piston) on a prismatic joint along world x whose line is offset by e = 0.02 m.
# Coordinates (q order): th = crank angle from world x (input), phi = rod angle relative
# to the crank (passive), s = slider position, the x of pin B (passive).
# Loop closed at B by a planar coincident constraint (2 equations).
# k = 3 coordinates, n = 1 input (th), m = 1 output (s), k - n = 2 constraint equations,
# n - m = 0 self-motion coordinates.
#
# Dead centres (crank and rod collinear; ds/dth = 0, so Lambda_q is singular there):
#   outer:  th = asin(e/(r + l))      = 0.044459089381771 rad,  q = (th, 0, 0.449555335859780)
#   inner:  th = pi + asin(e/(l - r)) = 3.221678233623452 rad,  q = (th, -pi, 0.249198715887542)
# Set e: 0 for the centred slider-crank (dead centres at th = 0 and pi).
name: slider_crank

parameters:
  r: 0.10                  # crank O-A
  l: 0.35                  # rod A-B
  e: 0.02                  # offset of the slider line from the crank pivot (along y)
  m_crank: 1.2             # crank with counterweight
  m_rod: 0.8
  m_piston: 0.6
  piston_d: 0.08           # piston diameter (drawing and inertia)
  # Initial configuration in closed form: rod to the right of A (cos psi > 0).
  th_0: "pi/2"
  psi_0: "asin((e - r*sin(th_0)) / l)"              # absolute rod angle
  phi_0: "psi_0 - th_0"
  s_0: "r*cos(th_0) + l*cos(psi_0)"

gravity: [0, -9.81, 0]

ground:
  points:
    O: [0, 0, 0]
  geometry:
    # cylinder liner walls above and below the piston's path
    - {shape: box, size: [0.25, 0.01, 0.08], origin: {xyz: [0.345, "e + piston_d/2 + 0.005", 0]}}
    - {shape: box, size: [0.25, 0.01, 0.08], origin: {xyz: [0.345, "e - piston_d/2 - 0.005", 0]}}

bodies:
  - name: crank
    mass: m_crank
    com: [0.01, 0, 0]      # the counterweight pulls the centre of mass towards O
    inertia: {izz: 0.004}
    points: {A: [r, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [r, 0, 0], radius: 0.015}
  - name: rod
    mass: m_rod
    com: ["0.4*l", 0, 0]   # big end at A is heavier
    inertia: {izz: "m_rod*l^2/12"}
    points: {B: [l, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [l, 0, 0], radius: 0.012}
  - name: piston
    mass: m_piston
    inertia: {izz: "m_piston*(piston_d^2 + 0.06^2)/12"}
    geometry:
      - {shape: box, size: [0.06, piston_d, 0.06]}

joints:
  # Crank pivot at O; th is the crank angle from world x.
  - {name: crank_pivot, type: revolute, parent: ground, child: crank, axis: [0, 0, 1], coordinate: th, initial: th_0}
  # Crank pin at A; phi is the rod angle relative to the crank.
  - {name: crank_pin, type: revolute, parent: crank, child: rod, origin: {xyz: [r, 0, 0]}, axis: [0, 0, 1], coordinate: phi, initial: phi_0}
  # Piston slides along world x on the line y = e; s is the x of the piston pin B.
  - {name: piston_slide, type: prismatic, parent: ground, child: piston, origin: {xyz: [0, e, 0]}, axis: [1, 0, 0], coordinate: s, initial: s_0}

constraints:
  # Wrist pin B, cut open: Phi = [x, y] of (r_B(rod) - r_origin(piston)) = 0.
  - {name: wrist_pin, type: coincident, planar: true, a: {body: rod, point: B}, b: {body: piston, point: origin}}

coordinates: [th, phi, s]

inputs: [th]

outputs:
  - {name: slider_x, coordinate: s}
