# Health of one robot agent. state: 0 waiting, 1 running, 2 fault_input_timeout, 3 shutdown
std_msgs/Header header
string robot
uint8 state
string detail
float64[] theta_hat
uint64 rejected_messages
float64 input_age
# Safety filter (docs/safety.md): whether it is on, how many commands it changed and
# how many of those were infeasible since the agent started, and the smallest
# barrier min_k h_k [m] of the last filtered command (+inf: nothing in view or off).
bool safety_filter
uint64 safety_interventions
uint64 safety_infeasible
float64 safety_min_barrier
