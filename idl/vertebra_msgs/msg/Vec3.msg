# A 3-vector; units and frame given where it is used.
float64 x
float64 y
float64 z
