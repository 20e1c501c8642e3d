name: slider_crank
parameters:
  r: 0.10
  l: 0.35
  e: 0.02
  m_crank: 1.2
  m_rod: 0.8
  m_piston: 0.6
  piston_d: 0.08
  th_0: "pi/2"
  psi_0: "asin((e - r*sin(th_0)) / l)"
  phi_0: "psi_0 - th_0"
  s_0: "r*cos(th_0) + l*cos(psi_0)"
gravity: [0, -9.81, 0]
ground:
  points:
    O: [0, 0, 0]
  geometry:
    - {shape: box, size: [0.25, 0.01, 0.08], origin: {xyz: [0.345, "e + piston_d/2 + 0.005", 0]}}
    - {shape: box, size: [0.25, 0.01, 0.08], origin: {xyz: [0.345, "e - piston_d/2 - 0.005", 0]}}
bodies:
  - name: crank
    mass: m_crank
    com: [0.01, 0, 0]
    inertia: {izz: 0.004}
    points: {A: [r, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [r, 0, 0], radius: 0.015}
  - name: rod
    mass: m_rod
    com: ["0.4*l", 0, 0]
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
  - {name: crank_pivot, type: revolute, parent: ground, child: crank, axis: [0, 0, 1], coordinate: th, initial: th_0}
  - {name: crank_pin, type: revolute, parent: crank, child: rod, origin: {xyz: [r, 0, 0]}, axis: [0, 0, 1], coordinate: phi, initial: phi_0}
  - {name: piston_slide, type: prismatic, parent: ground, child: piston, origin: {xyz: [0, e, 0]}, axis: [1, 0, 0], coordinate: s, initial: s_0}
constraints:
  - {name: wrist_pin, type: coincident, planar: true, a: {body: rod, point: B}, b: {body: piston, point: origin}}
coordinates: [th, phi, s]
inputs: [th]
outputs:
  - {name: slider_x, coordinate: s}
