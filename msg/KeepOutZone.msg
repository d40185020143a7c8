# An obstacle (no-fly zone) blocking the flight altitude. Accepted in requests for forward
# compatibility; the planner rejects a non-empty list until no-fly zones are implemented.
uint8 CYLINDER=0
uint8 POLYGON=1
uint8 type                         # CYLINDER or POLYGON
geometry_msgs/Point center         # CYLINDER: centre (x, y) [m]; z ignored
float64 radius_m                   # CYLINDER: radius [m]
geometry_msgs/Point[] vertices     # POLYGON: convex polygon (x, y) [m], at least 3 vertices
