# A dig cycle of the 20 t excavator with the bucket-tip outputs only
# (models/excavator_tip.yaml, n - m = 1) under extended operational space control (paper §5.2.2):
# from q0 the tip penetrates (5.3, 0, 0.5), drags toward the machine (4.2, 0, 0.45),
# lifts while swinging (3.4, 1.6, 2.2) and reaches the dump point (2.5, 3.3, 2.4)
# (C2 cubic spline). Stroke limits in the plant.
# This is scenarios/excavator_dig_eos.yaml with the paper's form of the null-space terms
# (kinetic_damping {c: 10, form: paper}, docs/format.md §21): the comparison
# of docs/results.md.
name: excavator_dig_eos_paper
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
    times: [0, 2, 4, 6, 8]
    values:                  # tip x, y, z
      - [4.533735309980, 0.0, 1.492101473142]
      - [5.3, 0.0, 0.5]
      - [4.2, 0.0, 0.45]
      - [3.4, 1.6, 2.2]
      - [2.5, 3.3, 2.4]
