# A heterogeneous team (Remark 3): three unicycles with different mass, inertia
# and head offset l_i, and three planar point masses with different masses, one
# of them with an unknown linear drag. Every robot runs the same law (4) with
# its own regressor; the bearings live in one plane (d = 2).
# Format: docs/scenario-format.md.
name: heterogeneous
description: "Mixed unicycles and planar point masses, heterogeneous unknown parameters"
seed: 7

robots:
  - name: uni_light
    model: {type: unicycle, mass: 0.8, inertia: 0.002, head_offset: 0.08}
    initial_pose: [-2.0, -1.5, 0.3]        # [x_o, y_o, phi]
  - name: uni_burger
    model: {type: unicycle, preset: turtlebot3_burger}
    initial_pose: [2.2, -1.8, 2.0]
  - name: uni_heavy
    model: {type: unicycle, mass: 2.5, inertia: 0.02, head_offset: 0.15}
    initial_pose: [0.5, 2.4, -1.2]
    gains: {k_c: 3, gamma: 0.8}           # per-robot override of controller.k_c / gamma
  - name: pm_small
    model: {type: point_mass, dim: 2, mass: 0.5}
    initial_pose: [-2.5, 1.8]             # q = [x, y]
  - name: pm_large
    model: {type: point_mass, dim: 2, mass: 3.0}
    initial_pose: [2.6, 1.2]
  - name: pm_drag
    model: {type: point_mass, dim: 2, mass: 1.3, drag: 0.4, drag_unknown: true}
    initial_pose: [0.0, -2.6]
    theta_hat: [0.5, 0.0]                 # [m, b]: a rough guess of the mass

# A random spanning tree plus extra edges (seed derived from the top-level seed).
graph: {type: random, extra_edge_probability: 0.3, weight: 1.0}

controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0.3}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 30, output_rate_hz: 50}
