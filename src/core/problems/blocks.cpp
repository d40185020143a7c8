#include "uav_relay_planner/problems/blocks.h"

#include <algorithm>

namespace uav_relay_planner {

int add_rate_bound(nlp::Problem& problem, const std::string& name, std::vector<nlp::Term> rate, double upper,
                   double start) {
  const int v = problem.add_variables(name, 1, 0.0, nlp::kInf, start);
  nlp::Row row;
  row.terms = std::move(rate);
  row.terms.push_back(nlp::linear(v, -1.0));
  row.upper = upper;
  problem.add_row(std::move(row));
  return v;
}

int add_eve_max(nlp::Problem& problem, double weight, const std::vector<EveRate>& eves) {
  if (eves.size() == 1) {
    problem.add_objective(nlp::linear(eves[0].var, -weight * eves[0].coef));
    return -1;
  }
  double worst = 0.0;
  for (const EveRate& e : eves) worst = std::max(worst, e.start);
  const int t = problem.add_variables("eve_max", 1, 0.0, nlp::kInf, worst);
  problem.add_objective(nlp::linear(t, -weight));
  for (const EveRate& e : eves) {
    nlp::Row row;
    row.terms.push_back(nlp::linear(e.var, e.coef));
    row.terms.push_back(nlp::linear(t, -1.0));
    row.upper = e.upper;
    problem.add_row(std::move(row));
  }
  return t;
}

}  // namespace uav_relay_planner
