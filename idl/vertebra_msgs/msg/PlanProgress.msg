# Published on rt/vertebra/plan_progress (ROS 2 topic vertebra/plan_progress)
# once per outer iteration of a solve and when a request changes state.
# The requesting client (participant GUID prefix of its request writer).
string client_id
string request_id
string server_name
# 1 queued, 2 running, 3 done
uint32 state
uint32 outer_iteration
uint32 inner_iterations
float64 cost
# Largest constraint-family violation, natural units.
float64 worst_violation
# Seconds since the server received the request.
float64 elapsed_s
