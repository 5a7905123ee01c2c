# A point in time: sec + nanosec * 1e-9 seconds.
int32 sec
uint32 nanosec
