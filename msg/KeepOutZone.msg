# (The core calls it NoFlyZone; the message has its own name so the two C++ types do not clash.)
# A no-fly zone blocking the flight altitude: a vertical cylinder or a convex prism. The planner
# keeps every slot and every straight flight between slots at least clearance_m outside it.
uint8 CYLINDER=0
uint8 POLYGON=1
uint8 type                         # CYLINDER or POLYGON
geometry_msgs/Point center         # CYLINDER: axis (x, y) [m]; z ignored
float64 radius_m                   # CYLINDER: radius [m], > 0
geometry_msgs/Point[] vertices     # POLYGON: convex polygon (x, y) [m] in order, 3 to 64 vertices; z ignored
