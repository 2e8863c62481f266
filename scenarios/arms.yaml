# Five planar two-link arms in a vertical plane reach a common joint
# configuration: the law (4) in joint space, q = [q1, q2] (d = 2), with bearings
# between joint vectors. Link masses, lengths and inertias differ from arm to
# arm and are unknown; gravity compensation is learned (theta_hat(0) = 0).
# delta is small (0.02 rad): the arms agree to about a degree.
# Format: docs/scenario-format.md.
name: arms
description: "Five heterogeneous two-link arms agree on a joint configuration (bearings in joint space)"
seed: 5

robots:
  - name: arm_0
    model: {type: two_link_arm, m1: 1.0, m2: 0.8, l1: 0.5, l2: 0.4, lc1: 0.25, lc2: 0.2, I1: 0.02, I2: 0.011}
    initial_pose: [0.9, -0.6]             # [q1, q2] [rad]
  - name: arm_1
    model: {type: two_link_arm, m1: 1.4, m2: 1.0, l1: 0.6, l2: 0.5, lc1: 0.3, lc2: 0.25, I1: 0.042, I2: 0.021}
    initial_pose: [-0.4, 0.8]
  - name: arm_2
    model: {type: two_link_arm, m1: 0.7, m2: 0.5, l1: 0.4, l2: 0.35, lc1: 0.2, lc2: 0.175, I1: 0.0093, I2: 0.0051}
    initial_pose: [0.2, 1.5]
  - name: arm_3
    model: {type: two_link_arm, m1: 1.2, m2: 0.9, l1: 0.55, l2: 0.45, lc1: 0.3, lc2: 0.2, I1: 0.03, I2: 0.015}
    initial_pose: [1.4, 0.3]
  - name: arm_4
    model: {type: two_link_arm, m1: 1.0, m2: 1.0, l1: 0.5, l2: 0.5, lc1: 0.25, lc2: 0.25, I1: 0.021, I2: 0.021}
    initial_pose: [-0.8, -1.0]

graph: {type: ring}
controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0.02}                    # [rad] in joint space
integrator: {type: rk4, step: 0.001}
simulation: {duration: 30, output_rate_hz: 50}
