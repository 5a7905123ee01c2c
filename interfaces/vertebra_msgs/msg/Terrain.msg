# flat, block, stairs, gap, slope, chimney, height_map
string name
# Unique keys; "friction_coefficient" is accepted by every terrain.
TerrainParam[] params
# name == "height_map" needs it (servers never read files named by a request).
bool has_height_map
HeightMap height_map
