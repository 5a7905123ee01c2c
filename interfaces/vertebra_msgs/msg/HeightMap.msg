# Inline height map: heights[j * cols + i] is the height in m at
# (origin_x + i * resolution, origin_y + j * resolution), world frame.
float64 origin_x
float64 origin_y
float64 resolution
uint32 rows
uint32 cols
float64[] heights
