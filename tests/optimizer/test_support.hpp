// Helpers shared by the optimizer tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hullopt/optimizer/problem.hpp"

namespace hullopt::opt::support {

inline std::filesystem::path shared_dir() {
  return HULLOPT_SHARED_DIR;
}

// The reference front of the ZDT problem in ../shared/reference/zdt (f1,f2 rows); empty when the
// shared folder is absent.
inline std::vector<Vec> reference_front(const std::string& upper_name) {
  const auto path = shared_dir() / "reference" / "zdt" / (upper_name + "_front1000.csv");
  std::ifstream in(path);
  std::vector<Vec> out;
  if (!in) return out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Vec p(2);
    char comma = 0;
    ss >> p[0] >> comma >> p[1];
    if (ss) out.push_back(p);
  }
  return out;
}

#define HULLOPT_REQUIRE_FRONT(front, name)             \
  if ((front).empty())                                 \
  GTEST_SKIP() << "../shared/reference/zdt/" << (name) \
               << "_front1000.csv not found (the shared folder is absent in a user's clone)"

inline std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "hullopt-optimizer-tests";
  std::filesystem::create_directories(dir);
  const auto p =
      dir / (name + "-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
             std::to_string(reinterpret_cast<std::uintptr_t>(&dir)));
  std::filesystem::remove(p);
  std::filesystem::remove(p.string() + "-wal");
  std::filesystem::remove(p.string() + "-shm");
  return p;
}

}  // namespace hullopt::opt::support
