# The target is outside the leg's workspace.
bool unreachable
# A joint was held at a limit.
bool limit_clamped
# |FK(q) - target| in m.
float64 distance
