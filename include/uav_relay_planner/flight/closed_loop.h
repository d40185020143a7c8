// The closed loop without ROS: the simulated vehicle flies a plan in wind, and whenever it drifts
// too far off its reference (or its relay falls short of what Bob's rate asks), the rest of the
// mission is planned again from its actual state (resume.h) and flown from there. The same rules
// as planner_node's closed loop (ros/replanner.h), so relay_fly measures what the ROS loop does.
//
// Time: the solve is instant on the simulated clock; the vehicle flies the old plan for the lead
// time (the time a solve on the ground and the uplink take), then switches at the segment's start.
#pragma once

#include <string>
#include <vector>

#include "uav_relay_planner/flight/vehicle_sim.h"
#include "uav_relay_planner/model/planner_options.h"
#include "uav_relay_planner/modes/mode_table.h"

namespace uav_relay_planner {

struct ClosedLoopOptions {
  double tracking_error_m = 25.0;       // replan when the vehicle is farther than this from its
                                        // reference [m]; 0 = never
  double shortfall_bits_per_hz = 5.0;   // ... or when Bob's shortfall since the running plan began
                                        // passes this [bits/Hz]; 0 = never
  double lead_time_s = 1.0;             // from the trigger to the segment's start [s] (the next
                                        // window boundary after it)
  double holdoff_s = 20.0;              // mission seconds a new plan (or a refused replan) runs
                                        // before the next trigger
  PlanMode mode = PlanMode::kAlternating;  // the segment's planner
  PlannerOptions planner;               // and its options
};

// Throws InputError naming the field ("closed_loop.tracking_error_m: ...").
void validate(const ClosedLoopOptions& options);

// One trigger of the loop.
struct ClosedLoopEvent {
  double t_s = 0.0;                 // mission time of the trigger [s]
  std::string reason;               // "tracking error 31.2 m" / "Bob's shortfall 5.4 bits/Hz"
  double segment_start_s = 0.0;     // mission time the segment takes over [s]
  int first_slot = 0;               // its first slot, 1-based in the mission's numbering
  bool published = false;           // a feasible segment worth switching to (ResumeResult),
                                    // flown from segment_start_s
  std::string message;              // the planner's status detail
  double segment_secrecy_bits_per_hz = 0.0;  // the segment's planned (guaranteed) secrecy [bits/Hz]
  double keep_secrecy_bits_per_hz = 0.0;     // keeping the old plan at the vehicle's offset [bits/Hz]
};

struct ClosedLoopFlight {
  FlightResult flight;                 // over the whole mission; planned_* are the first plan's;
                                       // realized = the sum over the plans flown (realized's per-slot
                                       // vectors are the last plan's)
  std::vector<ClosedLoopEvent> events;
  int segments_flown = 0;              // segments that took over
};

// Flies `plan` from t = 0 (on its reference, plus options.start_offset_m) to the mission's end
// with the loop closed. Throws InputError for bad options or a plan of another shape.
ClosedLoopFlight fly_closed_loop(const Scenario& scenario, const Plan& plan, const FlightOptions& options,
                                 const ClosedLoopOptions& loop);

}  // namespace uav_relay_planner
