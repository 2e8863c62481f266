# Health of one robot agent. state: 0 waiting, 1 running, 2 fault_input_timeout, 3 shutdown
std_msgs/Header header
string robot
uint8 state
string detail
float64[] theta_hat
uint64 rejected_messages
float64 input_age
