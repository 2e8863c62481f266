# Experiment 1 of Section V: six TurtleBot3 Burgers under law (21) rendezvous from
# random initial poses. Gains and threshold as in the paper: k_c = 5, gamma_i = 0.5,
# a_ij = 1, delta = 0.6 m, qd_i(0) = 0, theta_hat_i(0) = 0.
# Format: docs/scenario-format.md. Run: rendezvous run scenarios/experiment1_ideal.yaml
name: experiment1_ideal
description: "Section V, Experiment 1: six TurtleBot3 Burgers, law (21), practical bearing (22)"
seed: 1

team:
  count: 6
  name_prefix: tb3_                       # robots tb3_0 .. tb3_5 (node i is the paper's robot i+1)
  model: {type: unicycle, preset: turtlebot3_burger}   # the true m, I, l: unknown to the law
  initial:
    random:                               # "The initial positions and orientations of robots are set randomly"
      min: [-2.5, -2.5]                   # centroid box, a ~5 m square [m]
      max: [2.5, 2.5]
      heading: [-3.141592653589793, 3.141592653589793]
      min_separation: 0.8                 # between head points [m]; more than delta
  theta_hat: zeros                        # theta_hat_i(0) = 0

# Fig. 2 (the 6-robot topology) is missing from the text (NOTES item 7). The
# project's stand-in: the ring 0-1-2-3-4-5-0 plus the chords 0-3 and 1-4, a
# connected graph (Assumption 1) with 8 edges, a_ij = 1.
graph:
  type: edges
  weight: 1.0
  edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [0, 3], [1, 4]]

controller: {k_c: 5, gamma: 0.5, timing: continuous, isolated: damp_to_rest}
sensing: {delta: 0.6}                      # proximity threshold of (22) [m]
integrator: {type: rk4, step: 0.001}
simulation: {duration: 40, output_rate_hz: 50}
