# Collision study (issue 17, docs/safety.md): Experiment 1 as it ran on the robots
# (scenarios/experiment1.yaml: Section V's velocity path on a Burger's limits, 100 Hz
# motion capture), 200 seeds of random initial poses, bodies that only overlap
# (ghost) or push each other (contact), without and with the LiDAR-fed CBF safety
# filter. scripts/collision_study.py runs it for Experiment 1 and 2 on the Fig. 2
# stand-in graph and on the complete graph, and writes the tables of docs/safety.md:
#
#   scripts/collision_study.py --out out/collision_study
#   rendezvous sweep scenarios/collision_study.yaml      # this file alone: Experiment 1, stand-in graph
#
# Format: docs/scenario-format.md, docs/bodies.md (bodies), docs/safety.md (safety),
# docs/sweep.md (sweep).
name: collision_study
description: "Experiment 1 on the hardware path: ghost vs contact bodies, without and with the safety filter, 200 seeds"
seed: 1

team:
  count: 6
  name_prefix: tb3_
  model: {type: unicycle, preset: turtlebot3_burger}   # footprint: the Burger's 0.113 m disc
  initial:
    random:
      min: [-2.5, -2.5]
      max: [2.5, 2.5]
      heading: [-3.141592653589793, 3.141592653589793]
      min_separation: 0.8
  theta_hat: zeros

# The project's stand-in for Fig. 2 (NOTES item 7), as in experiment1.yaml.
graph:
  type: edges
  weight: 1.0
  edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [0, 3], [1, 4]]

controller: {k_c: 5, gamma: 0.5, timing: continuous, isolated: damp_to_rest}
sensing: {delta: 0.6}
integrator: {type: rk4, step: 0.001}
# A run succeeds when Delta = 1 has held for 2 s (it then stops); 60 s at most.
simulation: {duration: 60, output_rate_hz: 10, stop_after_rendezvous_s: 2}

realism:
  actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84, time_constant: 0.1}
  sensing: {sample_rate_hz: 100, rate: estimated, rate_cutoff_hz: 5}

bodies: {collision: ghost}
safety: {filter: none, margin: 0.05}

sweep:
  seeds: 200
  grid:
    bodies.collision: [ghost, contact]
    safety.filter: [none, cbf]
