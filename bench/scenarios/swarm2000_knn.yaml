# Benchmark of `rendezvous run` on a large team (issue 13): 2000 planar point masses
# on a symmetric 4-nearest-neighbour graph, 2 s at 1 kHz, recorded at 50 Hz.
# Run: rendezvous run bench/scenarios/swarm2000_knn.yaml --no-plots --out /tmp/swarm
name: swarm2000_knn
description: "2000 planar point masses, k-nearest graph (k = 4), 2 s at 1 kHz"
seed: 7

team:
  count: 2000
  name_prefix: pm_
  model: {type: point_mass, dim: 2, mass: 1.0}
  initial:
    random:
      min: [-50.0, -50.0]
      max: [50.0, 50.0]
      min_separation: 0.5
  theta_hat: zeros

graph: {type: knn, k: 4}
controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0.3}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 2, output_rate_hz: 50}
