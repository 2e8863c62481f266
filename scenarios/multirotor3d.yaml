# Point masses in R^3 under gravity: an idealised team of multirotors. The mass
# is unknown and theta_hat(0) = 0, so no robot starts with gravity compensation:
# the term Y theta_hat of (4), with the regressor column qdd_r + g e_z, learns
# it on line (theta_hat_i -> roughly m_i while the robots hover).
# Format: docs/scenario-format.md.
name: multirotor3d
description: "Point masses in 3-D with gravity 9.81 m/s^2; the unknown mass (and so the hover thrust) is learned"
seed: 3

team:
  count: 5
  name_prefix: mr_
  model: {type: point_mass, dim: 3, mass: 1.2, gravity: 9.81}
  initial:
    random:
      min: [-3.0, -3.0, 1.0]              # box of initial positions [m]
      max: [3.0, 3.0, 5.0]
      min_separation: 1.0
  theta_hat: zeros

graph: {type: knn, k: 2}                  # 2 nearest neighbours over the initial positions
controller: {k_c: 5, gamma: 2.0}
sensing: {delta: 0.5}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 30, output_rate_hz: 50}
