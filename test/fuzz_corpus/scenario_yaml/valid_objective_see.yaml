# The quadrotor scene planned for secret bits per joule (objective, README "Bits per joule").
alice: [0, 0, 0]
bob: [2000, 0, 0]
eves: [[1000, 100, 0]]
horizon_s: 120
max_speed_mps: 15
start: [200, -100]
end: [1800, -100]
objective: secrecy_energy_efficiency
vehicle: {propulsion: rotary_wing}
