# Everything robot i receives from the motion-capture role (Section V).
std_msgs/Header header      # stamp = stamp of robot i's own mocap pose
string robot
uint64 sequence_number
float64 heading             # phi [rad], from motion capture
float64 turn_rate           # omega [rad/s], from motion capture
bool pose_valid             # robot i's own pose is fresh
NeighbourBearing[] neighbours
