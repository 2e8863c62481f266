# Put a simulated robot down at a centroid pose, at rest (Experiment 2).
std_msgs/Header header
string robot
float64 x
float64 y
float64 yaw
