# Robustness study of Experiment 1 (docs/realism.md): six TurtleBot3 Burgers under
# law (21) on the Burger's limits, with a camera-like bearing sensor, swept over
# bearing noise x latency with 100 seeds of random initial poses per grid point.
#
#   rendezvous run   scenarios/robustness.yaml            # the base scenario, one run
#   rendezvous sweep scenarios/robustness.yaml --out out/robustness
#
# Format: docs/scenario-format.md (scenario), docs/realism.md (realism block),
# docs/sweep.md (sweep block).
name: robustness
description: "Experiment 1 on TurtleBot3 limits: bearing noise x latency, 100 seeds per point"
seed: 1

team:
  count: 6
  name_prefix: tb3_
  model: {type: unicycle, preset: turtlebot3_burger}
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
integrator: {type: rk4, step: 0.002}
# A run succeeds when Delta = 1 has held for 2 s (it then stops); 60 s at most.
simulation: {duration: 60, output_rate_hz: 10, stop_after_rendezvous_s: 2}

realism:
  # Section V's command path: (10) integrated virtually and saturated to the
  # Burger's 0.22 m/s and 2.84 rad/s, tracked by the robot with a 0.1 s lag.
  actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84, time_constant: 0.1}
  # A 20 Hz camera; gd_ij from the robot's own bearings (finite difference,
  # 5 Hz low-pass). Noise and latency are the swept keys below.
  sensing: {sample_rate_hz: 20, rate: estimated, rate_cutoff_hz: 5,
            noise_std_deg: 0, latency_s: 0}

sweep:
  seeds: 100
  grid:
    realism.sensing.noise_std_deg: [0, 2, 4, 6, 8, 10]
    realism.sensing.latency_s: [0, 0.05, 0.1, 0.15, 0.2]
