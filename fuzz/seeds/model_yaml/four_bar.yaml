name: four_bar
parameters:
  a: 0.10
  b: 0.35
  c: 0.30
  d: 0.40
  w: 0.025
  depth: 0.01
  m_crank: 0.4
  m_coupler: 0.7
  m_rocker: 0.6
  th2_0: "2*pi/3"
  Ax: "a*cos(th2_0)"
  Ay: "a*sin(th2_0)"
  f_AO4: "sqrt((d - Ax)^2 + Ay^2)"
  delta: "atan2(-Ay, d - Ax)"
  alpha: "acos((b^2 + f_AO4^2 - c^2) / (2*b*f_AO4))" # angle at A between A->O4 and A->B
  th3abs_0: "delta + alpha"
  th3_0: "th3abs_0 - th2_0"
  th4_0: "atan2(Ay + b*sin(th3abs_0), Ax + b*cos(th3abs_0) - d)"
gravity: [0, -9.81, 0]
ground:
  points:
    O2: [0, 0, 0]
    O4: [d, 0, 0]
  geometry:
    - {shape: box, size: [0.04, 0.04, depth], origin: {xyz: [0, -0.02, 0]}}
    - {shape: box, size: [0.04, 0.04, depth], origin: {xyz: [d, -0.02, 0]}}
bodies:
  - name: crank
    mass: m_crank
    com: ["a/2", 0, 0]
    inertia: {izz: "m_crank*(a^2 + w^2)/12"}
    points: {A: [a, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [a, 0, 0], radius: "w/2"}
  - name: coupler
    mass: m_coupler
    com: ["b/2", 0, 0]
    inertia: {izz: "m_coupler*(b^2 + w^2)/12"}
    points: {B: [b, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [b, 0, 0], radius: "w/2"}
  - name: rocker
    mass: m_rocker
    com: ["c/2", 0, 0]
    inertia: {izz: "m_rocker*(c^2 + w^2)/12"}
    points: {B: [c, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [c, 0, 0], radius: "w/2"}
joints:
  - {name: crank_pivot, type: revolute, parent: ground, child: crank, axis: [0, 0, 1], coordinate: th2, initial: th2_0}
  - {name: coupler_pin, type: revolute, parent: crank, child: coupler, origin: {xyz: [a, 0, 0]}, axis: [0, 0, 1], coordinate: th3, initial: th3_0}
  - {name: rocker_pivot, type: revolute, parent: ground, child: rocker, origin: {xyz: [d, 0, 0]}, axis: [0, 0, 1], coordinate: th4, initial: th4_0}
constraints:
  - {name: pin_B, type: coincident, planar: true, a: {body: coupler, point: B}, b: {body: rocker, point: B}}
coordinates: [th2, th3, th4]
inputs: [th2]
outputs:
  - {name: rocker_angle, rotation: {body: rocker}}
