# Self-motion tracking on the forestry crane (models/forestry_crane.yaml,
# n - m = 1) under extended operational space control (paper §5.4): the crane
# tip is held at its q0 position while the self-motion coordinate (v = V0^T q,
# the chart at q0: it trades the telescope against boom and jib, `compound check`
# shows the rates) follows v_d(t) = v(0) - 0.2 + 0.2 cos(2 pi t/4), from rest
# down to v(0) - 0.4 and back, twice (the telescope 0.37 m out).
# v(0) = -1.240577882921. Stroke limits in the plant; limit avoidance
# 5 cm inside the strokes.
# This is scenarios/crane_selfmotion_eos.yaml with the paper's form of the
# null-space terms (kinetic_damping {c: 10, form: paper}, docs/format.md §21).
name: crane_selfmotion_eos_paper
model: ../models/forestry_crane.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 5.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 2000, delta: 0.01}    # structural limits (plant)
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: {c: 10, form: paper}   # the paper's law as printed (§5.2)
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 8]
    values:                  # tip x, y, z held at z(q0)
      - [4.567838008412, 0.0, 1.797048788995]
      - [4.567838008412, 0.0, 1.797048788995]
  self_motion:
    gains: {kp: 100, kd: 20}
    offset: [-1.440577882921]
    terms:
      - [{amplitude: 0.2, period: 4, phase: 1.5707963267948966}]
