# Self-motion tracking on the 20 t excavator (models/excavator_tip.yaml,
# n - m = 1) under extended operational space control (paper §5.4): the bucket tip
# is held at its q0 position while the self-motion coordinate (v = V0^T q, the
# chart at q0: it turns the bucket about its tip, `compound check` shows the
# rates) follows v_d(t) = v(0) - 0.15 + 0.15 cos(2 pi t/4), from rest down to
# v(0) - 0.3 and back, twice (the bucket cylinder 8 cm out, the bucket 0.23 rad
# down). v(0) = 0.938036263604. Stroke limits in the plant; limit avoidance
# 5 cm inside the strokes.
# This is scenarios/excavator_selfmotion_eos.yaml with the paper's form of the
# null-space terms (kinetic_damping {c: 10, form: paper}, docs/format.md §21).
name: excavator_selfmotion_eos_paper
model: ../models/excavator_tip.yaml
duration: 8.0
formulation: baumgarte
integrator: {method: rk4, dt: 5.0e-4}
record: {dt: 0.01}
forces:
  - {type: joint_limits, stiffness: 1.0e4, delta: 0.01}    # structural limits (plant)
controller:
  type: extended_osc
  gains: {kp: 100, kd: 20}
  kinetic_damping: {c: 10, form: paper}   # the paper's law as printed (§5.2)
  limit_avoidance: {margin: 0.05, stiffness: 100, delta: 0.01}
  reference:
    type: cubic_spline
    times: [0, 8]
    values:                  # tip x, y, z held at z(q0)
      - [4.533735309983, 0.0, 1.492101473139]
      - [4.533735309983, 0.0, 1.492101473139]
  self_motion:
    gains: {kp: 100, kd: 20}
    offset: [0.788036263604]
    terms:
      - [{amplitude: 0.15, period: 4, phase: 1.5707963267948966}]
