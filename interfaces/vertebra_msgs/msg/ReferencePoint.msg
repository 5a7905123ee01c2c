# One point of an optional reference base path.
# Time in s, increasing, within [0, duration].
float64 t
# Base position r_IB in m, world frame.
Vec3 position
bool has_euler
# Base orientation theta_IB (ZYX roll, pitch, yaw) in rad.
Vec3 euler
