# Benchmark and example of sampled controller timing (zero-order hold) on the
# optimised engine: Experiment 1 (scenarios/experiment1_ideal.yaml) with the law
# evaluated at 100 Hz and u, theta_hat' held between ticks (docs/simulator.md,
# "Controller timing"); at 50 Hz this team diverges within 1 s.
# Run: rendezvous run bench/scenarios/experiment1_sampled.yaml --no-plots
name: experiment1_sampled
description: "Experiment 1, law (21) sampled at 100 Hz with zero-order hold"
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

controller: {k_c: 5, gamma: 0.5, timing: sampled, rate_hz: 100, isolated: damp_to_rest}
sensing: {delta: 0.6}                      # proximity threshold of (22) [m]
integrator: {type: rk4, step: 0.001}
simulation: {duration: 40, output_rate_hz: 50}
