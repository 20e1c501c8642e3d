name: material_loader
parameters:
  s_A2A3: 1.0
  L3: 2.0
  s_D1D2: 0.5
  L_CD: "sqrt(0.8275^2 + 0.5^2)"
  depth: 0.2
gravity: [0, -9.81, 0]
bodies:
  - name: carriage
    mass: 20
    com: [0, 0.3, 0]
    inertia: {izz: 2.0}
    points: {A1: [0, 0, 0]}
    geometry:
      - {shape: box, size: [0.8, 0.6, depth], origin: {xyz: [0, 0.3, 0]}}
  - name: lift
    mass: 4
    com: [0, 0, 0]
    inertia: {izz: 0.1}
    points: {A2: [0, 0, 0]}
    geometry:
      - {shape: box, size: [0.25, 0.25, depth]}
  - name: boom
    mass: 8
    com: [1, 0, 0]
    inertia: {izz: "8 * 2^2 / 12"}
    points: {A3: [s_A2A3, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [2, 0, 0], radius: 0.08}
  - name: stick
    mass: 5
    com: [1, 0, 0]
    inertia: {izz: "5 * 2^2 / 12"}
    points: {B1: [0, 0, 0], B2: [L3, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [L3, 0, 0], radius: 0.05}
  - name: slider
    mass: 1
    com: [0, 0, 0]
    inertia: {izz: 0.01}
    points: {C: [0, 0, 0]}
    geometry:
      - {shape: box, size: [0.15, 0.15, depth]}
  - name: bucket
    mass: 6
    com: [0.3, -0.2, 0]
    inertia: {izz: 0.4}
    points: {D2: [0, s_D1D2, 0]}
    geometry:
      - {shape: box, size: [0.6, 0.5, depth], origin: {xyz: [0.3, -0.15, 0]}}
joints:
  - {name: carriage_slide, type: prismatic, parent: ground, child: carriage, axis: [1, 0, 0], coordinate: q1, limits: [-1.0, 1.0]}
  - {name: lift_slide, type: prismatic, parent: carriage, child: lift, axis: [0, 1, 0], coordinate: q2, limits: [1.0, 3.0]}
  - {name: boom_pivot, type: revolute, parent: lift, child: boom, axis: [0, 0, 1], coordinate: q4}
  - {name: stick_slide, type: prismatic, parent: boom, child: stick, axis: [1, 0, 0], coordinate: q5, limits: [0.2, 1.5]}
  - {name: slider_slide, type: prismatic, parent: stick, child: slider, axis: [1, 0, 0], coordinate: q6, limits: [0.8, 1.45]}
  - {name: bucket_pivot, type: revolute, parent: stick, child: bucket, origin: {xyz: [L3, 0, 0]}, axis: [0, 0, 1], coordinate: q7}
actuators:
  - {name: lift_cylinder, type: linear, coordinate: q3, from: {body: carriage, point: A1}, to: {body: boom, point: A3}, limits: [1.5, 2.9]}
constraints:
  - {name: bar_CD, type: distance, a: {body: slider, point: C}, b: {body: bucket, point: D2}, length: L_CD}
coordinates: [q1, q2, q3, q4, q5, q6, q7]
inputs: [q1, q2, q3, q5, q6]
outputs:
  - {name: x_B2, point: {body: stick, point: B2}, component: x}
  - {name: y_B2, point: {body: stick, point: B2}, component: y}
  - {name: q7, coordinate: q7}
initial: {q1: 0, q2: 2, q3: "sqrt(5)", q4: 0, q5: 0.5, q6: 1.1725, q7: 0}
proximity:
  - {a: bucket, b: carriage, margin: 0.05}
