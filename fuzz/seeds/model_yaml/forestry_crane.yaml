name: forestry_crane
parameters:
  boom_length: 4.0
  link_length: 0.450668409802
gravity: [0, 0, -9.81]
bodies:
  - name: column
    mass: 400
    com: [0, 0, 1.0]
    inertia: {principal: ["400 * 2^2 / 12", "400 * 2^2 / 12", 8]}
    points: {boom_cyl_base: [0.35, 0, 0.7]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [0, 0, 2.0], radius: 0.18}
  - name: boom
    mass: 380
    com: [2.0, 0, 0]
    inertia: {principal: [3, "380 * boom_length^2 / 12", "380 * boom_length^2 / 12"]}
    points: {boom_cyl_eye: [1.1, 0, -0.25], jib_cyl_base: [1.4, 0, 0.35]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [boom_length, 0, 0], radius: 0.12}
  - name: rocker
    mass: 25
    com: [0.22, 0, 0]
    inertia: {principal: [0.1, 0.45, 0.45]}
    points: {link_eye: [0.45, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [0.45, 0, 0], radius: 0.04}
  - name: jib
    mass: 260
    com: [1.5, 0, 0]
    inertia: {principal: [2, "260 * 3.7^2 / 12", "260 * 3.7^2 / 12"]}
    points: {heel: [-0.4, 0, 0.0]}
    geometry:
      - {shape: capsule, from: [-0.4, 0, 0], to: [3.3, 0, 0], radius: 0.1}
  - name: extension
    mass: 310
    com: [2.0, 0, 0]
    inertia: {principal: [3, "310 * 2.4^2 / 12", "310 * 2.4^2 / 12"]}
    points: {tip: [2.4, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [2.4, 0, 0], radius: 0.07}
joints:
  - {name: slewing, type: revolute, parent: ground, child: column, origin: {xyz: [0, 0, 1.2]}, axis: [0, 0, 1], coordinate: slew, limits: [-2.0, 2.0]}
  - {name: boom_foot, type: revolute, parent: column, child: boom, origin: {xyz: [0.25, 0, 2.0]}, axis: [0, -1, 0], coordinate: boom_angle}
  - {name: rocker_pin, type: revolute, parent: boom, child: rocker, origin: {xyz: [3.55, 0, 0.3]}, axis: [0, -1, 0], coordinate: rocker_angle}
  - {name: knuckle, type: revolute, parent: boom, child: jib, origin: {xyz: [boom_length, 0, 0]}, axis: [0, -1, 0], coordinate: jib_angle}
  - {name: telescope, type: prismatic, parent: jib, child: extension, origin: {xyz: [0.9, 0, 0]}, axis: [1, 0, 0], coordinate: extension, limits: [0.05, 1.6]}
actuators:
  - {name: boom_cylinder, type: linear, coordinate: boom_cyl, from: {body: column, point: boom_cyl_base}, to: {body: boom, point: boom_cyl_eye}, limits: [1.40, 2.25]}
  - {name: jib_cylinder, type: linear, coordinate: jib_cyl, from: {body: boom, point: jib_cyl_base}, to: {body: rocker, point: link_eye}, limits: [2.30, 2.55]}
constraints:
  - {name: jib_link, type: distance, a: {body: rocker, point: link_eye}, b: {body: jib, point: heel}, length: link_length}
coordinates: [slew, boom_angle, rocker_angle, jib_angle, extension, boom_cyl, jib_cyl]
inputs: [slew, boom_cyl, jib_cyl, extension]
outputs:
  - {name: tip_x, point: {body: extension, point: tip}, component: x}
  - {name: tip_y, point: {body: extension, point: tip}, component: y}
  - {name: tip_z, point: {body: extension, point: tip}, component: z}
hydraulics:
  - {coordinate: boom_cyl, bore: 0.125, rod: 0.07, pressure_limit: 24.0e6, flow_limit: 3.0e-3}
  - {coordinate: jib_cyl, bore: 0.11, rod: 0.06, pressure_limit: 24.0e6, flow_limit: 3.0e-3}
  - {coordinate: extension, bore: 0.07, rod: 0.04, pressure_limit: 24.0e6, flow_limit: 3.0e-3}
  - {coordinate: slew, displacement: 0.006, pressure_limit: 24.0e6, flow_limit: 3.0e-3}
initial: {slew: 0, boom_angle: 0.6, rocker_angle: 1.0, jib_angle: -1.9, extension: 0.5, boom_cyl: 1.959873303372, jib_cyl: 2.415599049416}
