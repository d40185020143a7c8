// A fixed wing cannot hover (families/min_speed.cpp): a starting plan whose flown path has moves
// shorter than d = vehicle.fixed_wing.min_speed_mps * slot_s (a hover, the slow end of a line)
// keeps moving instead. Each maximal run of slow moves from point A to point B (both kept: a
// fixed start or end never moves) is flown again in the same number of moves, each of length
// l = d (1 + 1e-7) (at most V): straight moves of l towards B while more than one l is left, then
// a loiter: m chords of l on one circle from there to B, about 8 to 16 per turn (radius 1.3 l to
// 2.6 l, 2 m to 4 m at the defaults), or an out-and-back pair for two moves. A run of one slow
// move takes a neighbour move with it. Powers are unchanged. A rotary wing's plan, or one with no
// slow move, is returned as it is. Not handled: an acceleration limit at the loiter's ends, no-fly
// zones or the flight area around it (the loiter stays within 2 r of the hover point), and a
// flown path of a single slow move.
#pragma once

#include "uav_relay_planner/model/plan.h"
#include "uav_relay_planner/model/scenario.h"

namespace uav_relay_planner {

Plan keep_moving(const Scenario& scenario, Plan plan);

}  // namespace uav_relay_planner
