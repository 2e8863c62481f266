# Rendezvous flag (23) and total neighbour distance.
std_msgs/Header header
bool rendezvous
float64 total_distance
uint32 active_edges
uint32 stale_robots
float64 delta
