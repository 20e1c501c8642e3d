name: planar_3r
parameters:
  L1: 0.5
  L2: 0.4
  L3: 0.3
  m1: 6.0
  m2: 4.0
  m3: 2.0
  r_tube: 0.03
gravity: [0, -9.81, 0]
ground:
  geometry:
    - {shape: box, size: [0.2, 0.1, 0.2], origin: {xyz: [0, -0.1, 0]}}
bodies:
  - name: link1
    mass: m1
    com: ["0.55*L1", 0, 0]
    inertia: {izz: "m1*(L1^2 + 3*r_tube^2)/12"}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [L1, 0, 0], radius: r_tube}
  - name: link2
    mass: m2
    com: ["0.55*L2", 0, 0]
    inertia: {izz: "m2*(L2^2 + 3*r_tube^2)/12"}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [L2, 0, 0], radius: r_tube}
  - name: link3
    mass: m3
    com: ["0.5*L3", 0, 0]
    inertia: {izz: "m3*(L3^2 + 3*r_tube^2)/12"}
    points: {tip: [L3, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [L3, 0, 0], radius: "0.8*r_tube"}
joints:
  - {name: shoulder, type: revolute, parent: ground, child: link1, axis: [0, 0, 1], coordinate: q1, limits: ["-pi", "pi"], initial: 0.4}
  - {name: elbow, type: revolute, parent: link1, child: link2, origin: {xyz: [L1, 0, 0]}, axis: [0, 0, 1], coordinate: q2, limits: [-2.6, 2.6], initial: 0.9}
  - {name: wrist, type: revolute, parent: link2, child: link3, origin: {xyz: [L2, 0, 0]}, axis: [0, 0, 1], coordinate: q3, limits: [-2.6, 2.6], initial: 0.7}
coordinates: [q1, q2, q3]
inputs: [q1, q2, q3]
outputs:
  - {name: tip_x, point: {body: link3, point: tip}, component: x}
  - {name: tip_y, point: {body: link3, point: tip}, component: y}
proximity:
  - {a: link3, b: link1, margin: 0.02}
