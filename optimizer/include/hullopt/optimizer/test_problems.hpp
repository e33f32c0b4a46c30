// Test problems with known answers: ZDT1-4, ZDT6, the paper's T1 and T6, Binh-Korn, Tanaka, OSY
// (constrained, two objectives), Rosenbrock, constrained Rosenbrock and Hock-Schittkowski 71 (SQP).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hullopt/optimizer/problem.hpp"

namespace hullopt::opt {

// Names accepted by make_test_problem, for help texts.
std::vector<std::string> test_problem_names();

// dim = 0 takes the problem's usual dimension (ZDT1-3: 30, ZDT4/6: 10, T1: 2, T6: 30,
// rosenbrock: 2). Throws std::invalid_argument naming the problem or dimension when it is unknown
// or the dimension does not fit (Binh-Korn, Tanaka, OSY, HS71 and rosenbrock-c have fixed sizes).
Problem make_test_problem(const std::string& name, std::size_t dim = 0);

// Points on the analytic Pareto front (ZDT family, T1, T6): n points, f1 spread evenly over the
// front's f1 range (for ZDT3 over its five pieces). Empty when the front is not known in closed
// form.
std::vector<Vec> analytic_front(const std::string& name, std::size_t n = 1000);

// A sensible hypervolume reference point for the two-objective test problems; nullopt otherwise.
std::optional<Vec> hypervolume_reference(const std::string& name);

}  // namespace hullopt::opt
