# An eavesdropper known only roughly (issue 13's public example): Alice at (0,0,0), Bob at
# (1800,0,0), one eve estimated at (1550,-180,0) who may be anywhere within 100 m of it (a
# horizontal disk at its height). Free endpoints, T = 90 s, slot 0.5 s, Vmax 40 m/s, 10 dBm, 80 dB.
# Plans then maximise the guaranteed secrecy rate (each eve at its disk point nearest the UAV in
# every slot). Set uncertainty_radius_m: 0, or write the eve as [1550, -180, 0], for the nominal plan.

alice: [0, 0, 0]
bob: [1800, 0, 0]
eves:
  - {position: [1550, -180, 0], uncertainty_radius_m: 100}
altitude_m: 100
horizon_s: 90
slot_s: 0.5
max_speed_mps: 40
start: null
end: null
source_power_dbm: 10
relay_power_dbm: 10
ref_snr_db: 80
