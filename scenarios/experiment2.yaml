# Experiment 2 of Section V: after a first rendezvous, robot 5 is picked up at
# t = 28 s and put down ~3 m away from the group; the six robots converge again
# to a new point. Same team, gains and graph as experiment1.yaml.
# Format: docs/scenario-format.md. Run: rendezvous run scenarios/experiment2.yaml
name: experiment2
description: "Section V, Experiment 2: rendezvous, relocation of tb3_5 at t = 28 s, rendezvous again"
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

# Stand-in for the missing Fig. 2 (see experiment1.yaml): ring plus chords 0-3, 1-4.
graph:
  type: edges
  weight: 1.0
  edges: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [0, 3], [1, 4]]

controller: {k_c: 5, gamma: 0.5, timing: continuous, isolated: damp_to_rest}
sensing: {delta: 0.6}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 60, output_rate_hz: 50}

# Section V's pipeline as it ran on the robots (docs/realism.md):
# - the virtual controller integrates (10) under law (21) and sends its (v, omega) as
#   velocity commands, saturated to a Burger's 0.22 m/s and 2.84 rad/s; the robot
#   tracks them with a 0.1 s first-order lag;
# - motion capture (VICON in the paper, which does not state its rate; 100 Hz here)
#   supplies the bearings; gd_ij is the finite difference of the robot's own bearings
#   through a 5 Hz low-pass.
realism:
  actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84, time_constant: 0.1}
  sensing: {sample_rate_hz: 100, rate: estimated, rate_cutoff_hz: 5}

events:
  - time: 28.0
    relocate: {robot: tb3_5, pose: [4.0, 4.0, 0.0]}   # centroid pose [x_o, y_o, phi], at rest
