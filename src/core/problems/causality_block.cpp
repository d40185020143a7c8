#include "uav_relay_planner/problems/causality_block.h"

#include <algorithm>

namespace uav_relay_planner {

int add_causality_chain(nlp::Problem& problem, const std::string& name, const std::vector<Expression>& inflow,
                        const std::vector<int>& outflow, const std::vector<double>& start_buffer) {
  const int slots = static_cast<int>(inflow.size());
  const int first = problem.add_variables(name + ".buffer", slots - 1, 0.0, nlp::kInf, 0.0);
  for (int n = 1; n < slots; ++n) problem.set_variable(first + n - 1, 0.0, nlp::kInf, start_buffer[n]);
  problem.begin_constraints(name + ".causality");
  for (int n = 1; n < slots; ++n) {
    nlp::Row row;
    row.terms.push_back(nlp::linear(first + n - 1, 1.0));
    if (n > 1) row.terms.push_back(nlp::linear(first + n - 2, -1.0));
    for (nlp::Term term : inflow[n - 1].terms) {
      term.a = -term.a;  // every term is a * f(...)
      row.terms.push_back(term);
    }
    if (outflow[n] >= 0) row.terms.push_back(nlp::linear(outflow[n], 1.0));
    row.upper = inflow[n - 1].constant;
    problem.add_row(std::move(row));
  }
  return first;
}

std::vector<double> running_buffer(const std::vector<double>& inflow, const std::vector<double>& outflow) {
  std::vector<double> buffer(inflow.size(), 0.0);
  for (size_t n = 1; n < inflow.size(); ++n) buffer[n] = std::max(0.0, buffer[n - 1] + inflow[n - 1] - outflow[n]);
  return buffer;
}

}  // namespace uav_relay_planner
