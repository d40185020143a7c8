#include "uav_relay_planner/problems/causality_block.h"

#include <algorithm>

namespace uav_relay_planner {

ChainStart bob_chain_start(const Scenario& scenario) {
  if (!scenario.initial_state) return {};
  return {true, scenario.initial_state->bob_headroom_bits_per_hz()};
}

ChainStart eve_chain_start(const Scenario& scenario, size_t k) {
  if (!scenario.initial_state) return {};
  return {true, std::max(0.0, scenario.initial_state->eve_headroom_bits_per_hz(k))};
}

int add_causality_chain(nlp::Problem& problem, const std::string& name, const std::vector<Expression>& inflow,
                        const std::vector<int>& outflow, const std::vector<double>& start_buffer,
                        const ChainStart& chain_start) {
  const int slots = static_cast<int>(inflow.size());
  const int from = chain_start.carried ? 0 : 1;  // first row's slot
  const int first = problem.add_variables(name + ".buffer", slots - from, 0.0, nlp::kInf, 0.0);
  auto beta = [&](int n) { return first + n - from; };
  for (int n = from; n < slots; ++n) problem.set_variable(beta(n), 0.0, nlp::kInf, start_buffer[n]);
  problem.begin_constraints(name + ".causality");
  for (int n = from; n < slots; ++n) {
    nlp::Row row;
    row.terms.push_back(nlp::linear(beta(n), 1.0));
    if (n > from) row.terms.push_back(nlp::linear(beta(n - 1), -1.0));
    if (n > 0) {
      for (nlp::Term term : inflow[n - 1].terms) {
        term.a = -term.a;  // every term is a * f(...)
        row.terms.push_back(term);
      }
      row.upper = inflow[n - 1].constant;
    }
    if (n == 0) row.upper = chain_start.headroom;
    if (outflow[n] >= 0) row.terms.push_back(nlp::linear(outflow[n], 1.0));
    problem.add_row(std::move(row));
  }
  return first;
}

std::vector<double> running_buffer(const std::vector<double>& inflow, const std::vector<double>& outflow,
                                   const ChainStart& chain_start) {
  std::vector<double> buffer(inflow.size(), 0.0);
  if (chain_start.carried && !buffer.empty()) buffer[0] = std::max(0.0, chain_start.headroom - outflow[0]);
  for (size_t n = 1; n < inflow.size(); ++n) buffer[n] = std::max(0.0, buffer[n - 1] + inflow[n - 1] - outflow[n]);
  return buffer;
}

}  // namespace uav_relay_planner
