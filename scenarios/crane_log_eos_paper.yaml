# A log-loading path of the forestry crane (models/forestry_crane.yaml, n - m = 1)
# under extended operational space control (paper §5.2.2):
# from q0 the tip reaches out to a log beside the machine (5.3, 1.0, 1.2), lifts
# it (5.5, 1.0, 2.8), slews toward the load space (3.0, -2.5, 2.6) and lowers it
# onto the bunk (2.5, -3.0, 1.8) (C2 cubic spline). Stroke limits in the plant.
# This is scenarios/crane_log_eos.yaml with the paper's form of the null-space terms
# (kinetic_damping {c: 10, form: paper}, docs/format.md §21): the comparison
# of docs/results.md.
name: crane_log_eos_paper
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
    times: [0, 2, 4, 6, 8]
    values:                  # tip x, y, z
      - [4.567838, 0.0, 1.797049]
      - [5.3, 1.0, 1.2]
      - [5.5, 1.0, 2.8]
      - [3.0, -2.5, 2.6]
      - [2.5, -3.0, 1.8]
