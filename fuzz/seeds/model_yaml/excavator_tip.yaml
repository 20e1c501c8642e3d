name: excavator_tip
parameters:
  boom_length: 5.7
  arm_length: 2.9
  link_length: 0.561982708681
gravity: [0, 0, -9.81]
bodies:
  - name: undercarriage
    mass: 8000
    com: [0, 0, 0.45]
    inertia: {principal: ["8000 * (3.2^2 + 0.9^2) / 12", "8000 * (4.5^2 + 0.9^2) / 12", "8000 * (4.5^2 + 3.2^2) / 12"]}
    geometry:
      - {shape: box, size: [4.5, 3.2, 0.9], origin: {xyz: [0, 0, 0.45]}}
  - name: upper
    mass: 9000
    com: [-0.6, 0, 0.7]
    inertia: {principal: ["9000 * (2.8^2 + 1.4^2) / 12", "9000 * (4.5^2 + 1.4^2) / 12", "9000 * (4.5^2 + 2.8^2) / 12"]}
    points: {boom_cyl_base: [0.75, 0, 0.25]}
    geometry:
      - {shape: box, size: [4.5, 2.8, 1.4], origin: {xyz: [-0.6, 0, 0.7]}}
  - name: boom
    mass: 1800
    com: [2.6, 0, 0.1]
    inertia: {principal: [78, "1800 * boom_length^2 / 12", "1800 * boom_length^2 / 12"]}
    points: {boom_cyl_eye: [2.3, 0, -0.35], arm_cyl_base: [2.8, 0, 0.45]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [boom_length, 0, 0], radius: 0.3}
  - name: arm
    mass: 900
    com: [1.1, 0, 0]
    inertia: {principal: [16, "900 * 3.6^2 / 12", "900 * 3.6^2 / 12"]}
    points: {arm_cyl_eye: [-0.7, 0, -0.2], bucket_cyl_base: [0.3, 0, 0.4]}
    geometry:
      - {shape: capsule, from: [-0.7, 0, -0.2], to: [arm_length, 0, 0], radius: 0.2}
  - name: rocker
    mass: 60
    com: [0.3, 0, 0]
    inertia: {principal: [0.5, 1.8, 1.8]}
    points: {link_eye: [0.6, 0, 0]}
    geometry:
      - {shape: capsule, from: [0, 0, 0], to: [0.6, 0, 0], radius: 0.06}
  - name: bucket
    mass: 750
    com: [0.6, 0, 0.25]
    inertia: {principal: [160, 130, 170]}
    points: {link_pin: [-0.1, 0, 0.42], tip: [1.45, 0, 0]}
    geometry:
      - {shape: box, size: [1.4, 1.2, 0.8], origin: {xyz: [0.7, 0, 0.3]}}
joints:
  - {name: track_frame, type: fixed, parent: ground, child: undercarriage}
  - {name: swing_bearing, type: revolute, parent: undercarriage, child: upper, origin: {xyz: [0, 0, 1.0]}, axis: [0, 0, 1], coordinate: swing, limits: [-3.1, 3.1]}
  - {name: boom_foot, type: revolute, parent: upper, child: boom, origin: {xyz: [0.15, 0, 1.05]}, axis: [0, -1, 0], coordinate: boom_angle}
  - {name: arm_pin, type: revolute, parent: boom, child: arm, origin: {xyz: [boom_length, 0, 0]}, axis: [0, -1, 0], coordinate: arm_angle}
  - {name: rocker_pin, type: revolute, parent: arm, child: rocker, origin: {xyz: [2.45, 0, 0.3]}, axis: [0, -1, 0], coordinate: rocker_angle}
  - {name: bucket_pin, type: revolute, parent: arm, child: bucket, origin: {xyz: [arm_length, 0, 0]}, axis: [0, -1, 0], coordinate: bucket_angle}
actuators:
  - {name: boom_cylinder, type: linear, coordinate: boom_cyl, from: {body: upper, point: boom_cyl_base}, to: {body: boom, point: boom_cyl_eye}, limits: [1.80, 2.85]}
  - {name: arm_cylinder, type: linear, coordinate: arm_cyl, from: {body: boom, point: arm_cyl_base}, to: {body: arm, point: arm_cyl_eye}, limits: [2.40, 3.45]}
  - {name: bucket_cylinder, type: linear, coordinate: bucket_cyl, from: {body: arm, point: bucket_cyl_base}, to: {body: rocker, point: link_eye}, limits: [2.34, 2.68]}
constraints:
  - {name: bucket_link, type: distance, a: {body: rocker, point: link_eye}, b: {body: bucket, point: link_pin}, length: link_length}
coordinates: [swing, boom_angle, arm_angle, rocker_angle, bucket_angle, boom_cyl, arm_cyl, bucket_cyl]
inputs: [swing, boom_cyl, arm_cyl, bucket_cyl]
outputs:
  - {name: tip_x, point: {body: bucket, point: tip}, component: x}
  - {name: tip_y, point: {body: bucket, point: tip}, component: y}
  - {name: tip_z, point: {body: bucket, point: tip}, component: z}
hydraulics:
  - {coordinate: boom_cyl, bore: "0.12 * sqrt(2)", rod: "0.085 * sqrt(2)", pressure_limit: 34.3e6, flow_limit: 3.4e-3}
  - {coordinate: arm_cyl, bore: 0.14, rod: 0.10, pressure_limit: 34.3e6, flow_limit: 3.4e-3}
  - {coordinate: bucket_cyl, bore: 0.12, rod: 0.085, pressure_limit: 34.3e6, flow_limit: 3.4e-3}
  - {coordinate: swing, displacement: 0.016, pressure_limit: 28.0e6, flow_limit: 3.4e-3}
initial: {swing: 0, boom_angle: 0.7, arm_angle: -2.1, rocker_angle: 1.2, bucket_angle: -0.5, boom_cyl: 2.444048608070, arm_cyl: 3.091303627848, bucket_cyl: 2.411542725359}
