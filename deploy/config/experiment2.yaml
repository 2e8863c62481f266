# Section V, Experiment 2, distributed: six TurtleBot3 Burgers, a bearing
# service (motion-capture role), one agent per robot and the fleet simulator.
# Run: rendezvous-fleet up deploy/config/experiment2.yaml --duration 60
# Against real robots: copy this file, set simulator.enabled: false, point
# topics at the robots' namespaces (docs/deployment.md).
name: experiment2
robots: [tb3_0, tb3_1, tb3_2, tb3_3, tb3_4, tb3_5]
graph:
  # Stand-in for the missing Fig. 2 (as scenarios/experiment2.yaml): ring plus chords 0-3, 1-4.
  # a_ij scaled from the paper's 1 to 0.06 so |qd_r| <= deg * a_ij stays near the Burger's 0.22 m/s.
  weight: 0.06
  edges: [[tb3_0, tb3_1], [tb3_1, tb3_2], [tb3_2, tb3_3], [tb3_3, tb3_4], [tb3_4, tb3_5],
          [tb3_5, tb3_0], [tb3_0, tb3_3], [tb3_1, tb3_4]]
topics:
  cmd_vel: "/{robot}/cmd_vel"
  cmd_vel_type: twist          # TurtleBot3 with enable_stamped_cmd_vel: false (the default)
  mocap_pose: "/vrpn_mocap/{robot}/pose"
  odom: "/{robot}/odom"
  bearings: "/{robot}/bearings"
  agent_status: "/{robot}/agent_status"
  rendezvous_status: "/rendezvous/status"
  relocate: "/fleet_sim/relocate"
sensing: {delta: 0.6, stale_timeout: 0.3, velocity_filter: 1.0, status_rate_hz: 20}
agent:
  k_c: 5
  gamma: 0.5
  isolated: damp_to_rest
  head_offset: 0.1
  virtual_mass: 1.0
  virtual_inertia: 2.45e-3
  limits: {max_linear: 0.22, max_angular: 2.84}
  input_timeout: 0.3
  watchdog_rate_hz: 50
  heading_source: bearings
  velocity_source: virtual
  theta_hat0: [0, 0]
  persist_theta_hat: true
  state_dir: fleet_runs/experiment2/state
simulator:
  enabled: true
  rate_hz: 200
  mocap_rate_hz: 100
  odom_rate_hz: 50
  time_constant: 0.1
  command_timeout: 0.5
  head_offset: 0.1
  limits: {max_linear: 0.22, max_angular: 2.84}
  footprint_radius: 0.11   # the Burgers' discs, seen by the simulated LDS-01 on /{robot}/scan
  initial:
    tb3_0: [-1.2, -1.0, 0.5]
    tb3_1: [1.3, -1.1, 2.0]
    tb3_2: [1.5, 0.6, -2.5]
    tb3_3: [0.2, 1.4, 1.0]
    tb3_4: [-1.4, 1.2, -1.0]
    tb3_5: [-0.3, -1.5, 3.0]
# The agents' safety filter on their scans (docs/safety.md): `filter: cbf` turns it on.
safety: {filter: none, margin: 0.05}
transport: {kind: shm}
log_dir: fleet_runs/experiment2
events:
  - time: 25
    relocate: {robot: tb3_5, pose: [1.8, 1.8, 0.0]}
