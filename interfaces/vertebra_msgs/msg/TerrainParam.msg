# One named numeric terrain parameter (include/vertebra/terrain/terrain_factory.h, e.g. "start", "height").
string key
float64 value
