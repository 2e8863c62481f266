# Benchmark and example of the ideal bearing (2) (delta = 0) on the optimised engine:
# Experiment 1 (scenarios/experiment1_ideal.yaml) with sensing.coincidence: merge, an
# edge shorter than 5 cm latched off (docs/simulator.md, "The ideal law (delta = 0)
# and coincidence"). Run: rendezvous run bench/scenarios/experiment1_delta0_merge.yaml --no-plots
name: experiment1_delta0_merge
description: "Experiment 1 with the ideal bearing (2), coincident neighbours merged"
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
sensing: {delta: 0, coincidence: merge, coincidence_radius: 0.05}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 40, output_rate_hz: 50}
