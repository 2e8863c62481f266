# One neighbour j of robot i: practical bearing (22) and its rate.
string neighbour
bool active        # |p_j - p_i| > delta
bool valid         # the neighbour's pose is fresh
float64[2] g       # unit bearing from robot i's head point to j's (world frame)
float64[2] g_dot   # bearing rate
