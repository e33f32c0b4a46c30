// A problem whose evaluations are runs of an external program (as DAKOTA's analysis driver).
// Per design, hullopt makes a fresh folder, writes the design to `design.in` there, runs
// `PROGRAM [ARGS...] design.in result.out` in that folder (stdout and stderr to `log.txt`) and
// reads `result.out`. Both formats are in docs/optimizer.md.
#pragma once

#include <string>
#include <vector>

#include "hullopt/optimizer/problem.hpp"

namespace hullopt::opt {

struct ExecSpec {
  std::string program;            // a path, or a name looked up on PATH
  std::vector<std::string> args;  // put before the two file names
  Vec lower, upper;
  std::size_t n_obj = 1, n_ineq = 0, n_eq = 0;
  std::optional<Vec> x0;
  std::string workdir = "hullopt-runs";  // where the per-evaluation folders go
  bool keep = false;                     // keep folders of successful runs too (failures always)
};

// Throws std::invalid_argument naming what is wrong.
Problem make_exec_problem(const ExecSpec& spec);

// Reads a TOML problem file (keys in docs/optimizer.md). Relative paths are relative to the file.
// Throws std::invalid_argument naming the file, the key and the line.
ExecSpec load_exec_spec(const std::string& path);

// The two text formats, exposed for tests and for users' drivers written in C++.
std::string format_design(const Vec& x, std::size_t n_obj, std::size_t n_ineq, std::size_t n_eq);
// Parses result text; throws std::runtime_error with the reason (a "fail" line, bad counts...).
Outcome parse_result(const std::string& text, std::size_t n_obj, std::size_t n_ineq,
                     std::size_t n_eq);

}  // namespace hullopt::opt
