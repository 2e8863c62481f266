# The paper's adaptive law against the baselines it improves on (docs/baselines.md):
# Experiment 1's six TurtleBot3 Burgers, graph and gains, every law on the same
# seeds of random initial poses (common random numbers, docs/sweep.md).
#
#   rendezvous run   scenarios/compare_laws.yaml            # the base scenario, adaptive law
#   rendezvous sweep scenarios/compare_laws.yaml --out out/compare_laws
#
# controller.law (docs/scenario-format.md):
#   adaptive   law (21), theta_hat adapted (the paper)
#   frozen     law (21) with theta_hat frozen at theta_hat(0) = 0
#   known      law (21) with theta_hat = the model's true [m, I/l^2], not adapted
#   kinematic  qd = sum_j a_ij g_ij sent as the velocity command (single integrator)
# All four go through Section V's velocity path, the one path a kinematic law can
# drive: the force laws run against the virtual dynamics (10) whose (v, omega) is
# the command, the kinematic law's head velocity is turned into (v, omega) by
# inverting (12); the robot tracks the command with a 0.1 s lag. No speed limits,
# so the peak speeds compare the laws (with the Burger's 0.22 m/s every law
# saturates: --set realism.actuation.max_speed=0.22 --set realism.actuation.max_turn_rate=2.84).
name: compare_laws
description: "Experiment 1, adaptive law (21) vs frozen, known-parameter and kinematic baselines"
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

controller: {k_c: 5, gamma: 0.5, timing: continuous, isolated: damp_to_rest, law: adaptive}
sensing: {delta: 0.6}
integrator: {type: rk4, step: 0.001}
# A run succeeds when Delta = 1 has held for 2 s (it then stops); 60 s at most.
simulation: {duration: 60, output_rate_hz: 50, stop_after_rendezvous_s: 2}

realism:
  actuation: {command: velocity, time_constant: 0.1}

sweep:
  seeds: 50
  grid:
    controller.law: [adaptive, frozen, known, kinematic]
