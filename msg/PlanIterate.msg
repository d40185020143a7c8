# One row of the objective history: the plan after an inner step of a stage.
int32 outer                        # AO iteration (0 = the initial plan)
int32 inner                        # inner iteration within the stage
string stage                       # initial | restore | power | trajectory | joint | ...
string member                      # who computed it: the mode, or in best the portfolio member
                                   # (ao, static, ferry, continuation, joint, ...); its rates are
                                   # that member's own, not the best so far
float64 secrecy_rate_bits_per_hz   # sum over slots [bits/Hz]
float64 avg_secrecy_rate_bps_hz    # average secrecy rate [bits/s/Hz]
float64 max_violation              # scaled worst constraint violation (see evaluator.h)
bool feasible
int32 ipopt_iterations             # Ipopt iterations of this step
float64 elapsed_s                  # since the solve started [s]
