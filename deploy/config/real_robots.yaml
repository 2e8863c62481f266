# Real TurtleBot3 Burgers: the same fleet as experiment2.yaml without the
# simulator. vrpn_mocap publishes /vrpn_mocap/<robot>/pose; each robot runs
# turtlebot3_bringup in namespace <robot> (cmd_vel as Twist).
# Run: rendezvous-fleet up deploy/config/real_robots.yaml  (no simulator is started)
name: real_robots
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
  state_dir: fleet_runs/real/state
simulator: {enabled: false}
# Agents may run on the robots or on the host; UDP on the lab network.
# `filter: cbf` filters cmd_vel with each robot's own /{robot}/scan and /{robot}/odom;
# a Burger's LDS-01 sits 32 mm behind the axle.
safety: {filter: none, margin: 0.05, body_radius: 0.11, sensor_offset: [-0.032, 0.0]}
transport: {kind: udp}
log_dir: fleet_runs/real
