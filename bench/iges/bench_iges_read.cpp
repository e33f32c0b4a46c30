// Wall time and peak memory of read_iges on the shared reference hulls (or the files given).
// Usage: bench_iges_read [FILE...] [--repeat N]
// Peak RSS is the process's high-water mark, so give one file per run for a per-file figure.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hullopt/iges/iges.hpp"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    const std::string hulls = std::string(HULLOPT_SHARED_DIR) + "/reference/hulls/";
    files = {hulls + "kvlcc2/ship_kvlcc2.igs", hulls + "kcs/ship_kcs.igs"};
  }
  std::printf("peak RSS before reading: %.1f MiB\n", peak_rss_mib());
  for (const std::string& file : files) {
    std::vector<double> seconds;
    hullopt::iges::IgesModel model;
    for (int r = 0; r < repeat; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      try {
        model = hullopt::iges::read_iges(file);
      } catch (const hullopt::iges::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
      }
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf(
        "%s: %d faces (%d trimmed), read_iges wall min %.3f s, median %.3f s over %d; "
        "peak RSS %.1f MiB\n",
        file.c_str(), model.faces, model.trimmed_faces, seconds.front(),
        seconds[seconds.size() / 2], repeat, peak_rss_mib());
  }
  return 0;
}
