alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
start: [200, -100]
end: [1800, -100]
no_fly_zones: [{center: [200, -100], radius_m: 50}]
flight_area: {min_x: 0, max_x: 100, min_y: 0, max_y: 100}
