# Planar four-bar linkage, Grashof crank-rocker, in the x-y plane; gravity along -y; SI units.
#
#        B o---------------o B          coupler A-B (b = 0.35 m), rocker O4-B (c = 0.30 m)
#         /                 \
#      A o                   \
#       /  crank (a = 0.10 m) \
#   O2 o======== ground =======o O4     ground O2-O4 (d = 0.40 m) along world x
#
# Dimensions: s + l = a + d = 0.50 <= p + q = b + c = 0.65 and the crank is the
# shortest link next to the ground, so the crank turns fully and the rocker oscillates.
# Transmission angle (coupler-rocker) between 54.31 deg and 100.29 deg.
#
# Coordinates (q order): th2 = crank angle from world x (input), th3 = coupler angle
# relative to the crank (passive), th4 = rocker angle from world x (passive).
# Loop closed at B by a planar coincident constraint (2 equations).
# k = 3 coordinates, n = 1 input (th2), m = 1 output (rocker rotation),
# k - n = 2 constraint equations, n - m = 0 self-motion coordinates.
#
# Singular positions (for singularity-detection tests), open assembly branch (B above O2-O4):
#  * Dead centres: crank and coupler collinear. There the rocker is at an extreme
#    position, d(th4)/d(th2) = 0, so Lambda_q = [Phi_q; s_q] is singular (rank 2);
#    Omega_q = [Phi_q; r_q] stays regular (min singular value 0.2247 and 0.2984).
#      - extended (A between O2 and B):
#          th2 = acos(((a+b)^2 + d^2 - c^2) / (2 (a+b) d)) = 0.712171787126178 rad (40.8044 deg)
#          q = (th2, th3, th4) = (0.712171787126178, 0, 1.770028414040068)
#      - folded (coupler back over the crank):
#          th2 = pi + acos(((b-a)^2 + d^2 - c^2) / (2 (b-a) d)) = 3.988237616911605 rad (228.5092 deg)
#          q = (3.988237616911605, -pi, 2.467462146922478)   (th3 = -pi on the branch of q0)
#  * Coupler and rocker are never collinear in this crank-rocker (that needs
#    |O4 - A| = b + c or |b - c|, but |O4 - A| stays in [d - a, d + a] = [0.30, 0.50]
#    inside (0.05, 0.65)), so Omega_q is regular for every crank angle (min over a
#    full turn ~0.20).
name: four_bar

parameters:
  a: 0.10                  # crank O2-A
  b: 0.35                  # coupler A-B
  c: 0.30                  # rocker O4-B
  d: 0.40                  # ground O2-O4
  w: 0.025                 # bar width (inertia and drawing)
  depth: 0.01              # bar thickness out of plane (drawing)
  m_crank: 0.4             # steel bar 25 x 10 mm plus hub
  m_coupler: 0.7
  m_rocker: 0.6
  # Initial configuration in closed form (open branch, B above the line A-O4).
  th2_0: "2*pi/3"                                   # crank angle at q0
  Ax: "a*cos(th2_0)"                                # crank tip A
  Ay: "a*sin(th2_0)"
  f_AO4: "sqrt((d - Ax)^2 + Ay^2)"                  # |O4 - A|
  delta: "atan2(-Ay, d - Ax)"                       # direction of O4 - A
  alpha: "acos((b^2 + f_AO4^2 - c^2) / (2*b*f_AO4))" # angle at A between A->O4 and A->B
  th3abs_0: "delta + alpha"                         # absolute coupler angle
  th3_0: "th3abs_0 - th2_0"                         # relative coupler angle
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
  # Crank pivot at O2; th2 is the crank angle from world x.
  - {name: crank_pivot, type: revolute, parent: ground, child: crank, axis: [0, 0, 1], coordinate: th2, initial: th2_0}
  # Crank-coupler pin at A; th3 is the coupler angle relative to the crank.
  - {name: coupler_pin, type: revolute, parent: crank, child: coupler, origin: {xyz: [a, 0, 0]}, axis: [0, 0, 1], coordinate: th3, initial: th3_0}
  # Rocker pivot at O4; th4 is the rocker angle from world x.
  - {name: rocker_pivot, type: revolute, parent: ground, child: rocker, origin: {xyz: [d, 0, 0]}, axis: [0, 0, 1], coordinate: th4, initial: th4_0}

constraints:
  # Coupler-rocker pin at B, cut open to make the joints a tree:
  # Phi = [x, y] of (r_B(coupler) - r_B(rocker)) = 0.
  - {name: pin_B, type: coincident, planar: true, a: {body: coupler, point: B}, b: {body: rocker, point: B}}

coordinates: [th2, th3, th4]

inputs: [th2]

outputs:
  # Rocker angle from world x (equal to th4 on this model).
  - {name: rocker_angle, rotation: {body: rocker}}
