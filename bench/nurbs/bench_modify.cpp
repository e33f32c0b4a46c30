// Time of one design evaluation's geometry, as a study runs it thousands of times: blend of the
// generated V and U parents, section shift, hydrostatics of the result; and the pieces; then the
// same on the compatible-refit layout.
#include <cstdio>
#include <ctime>
#include <functional>

#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/modify_hull.hpp"
#include "hullopt/nurbs/refit.hpp"

using namespace hullopt::nurbs;

namespace {

// Mean process CPU time over `reps` runs after one warm-up, in milliseconds (CPU time, not wall
// time: the figures stay meaningful on a shared, loaded machine; the code is single-threaded).
double time_ms(int reps, const std::function<void()>& f) {
  f();
  const auto cpu = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  };
  const double t0 = cpu();
  for (int k = 0; k < reps; ++k) f();
  return (cpu() - t0) / reps;
}

}  // namespace

int main() {
  TankerParameters p;
  p.stern = 0.0;
  const HullSurface v = generate_tanker(p);
  p.stern = 1.0;
  const HullSurface u = generate_tanker(p);
  const Parents parents{&v, &u};
  const Design design{0.4, 0.6, -0.5};
  const DesignLimits limits;
  const Reference ref = make_reference(v);
  volatile double sink = 0.0;
  const int reps = 10;
  const HullSurface b = blend(v, u, design.t);
  const Hydrostatics hb = hydrostatics(b);
  std::printf(
      "generated tanker parents (2 patches, %d x %d poles), design T %.2f dCp %.2f dLp %.2f, %d "
      "runs each\n",
      v.patches[0].surface.count_u, v.patches[0].surface.count_v, design.t, design.dcp, design.dlp,
      reps);
  std::printf("  blend                      %8.3f ms\n",
              time_ms(reps, [&] { sink = blend(v, u, design.t).lpp; }));
  std::printf("  hydrostatics               %8.3f ms\n",
              time_ms(reps, [&] { sink = hydrostatics(b).volume; }));
  std::printf("  plan_shift (given hydro.)  %8.3f ms\n", time_ms(reps, [&] {
                sink = plan_shift(b, hb, HalfBody::aft, design.dcp * limits.dcp_max,
                                  design.dlp * limits.dlp_max)
                           .beta;
              }));
  std::printf("  modify (blend + shift)     %8.3f ms\n",
              time_ms(reps, [&] { sink = modify(parents, design).lpp; }));
  std::printf("  modify + hydrostatics      %8.3f ms\n",
              time_ms(reps, [&] { sink = hydrostatics(modify(parents, design)).volume; }));
  std::printf("  evaluate_design            %8.3f ms\n", time_ms(reps, [&] {
                sink = evaluate_design(parents, design, ref).hydrostatics.volume;
              }));
  // The same design on the compatible-refit layout (what a blend with a shipyard file runs on):
  // the generated parents refit onto it exactly, so only the pole count differs.
  for (const auto& [pu, pv] : {std::pair{111, 63}, std::pair{57, 33}}) {
    RefitLayout layout;
    layout.poles_u = pu;
    layout.poles_v = pv;
    const HullSurface rv = refit(v, layout), ru = refit(u, layout);
    const Parents refit_parents{&rv, &ru};
    const Reference refit_ref = make_reference(rv);
    std::printf("refit layout %d x %d poles per patch:\n", pu, pv);
    std::printf("  refit (one generated parent) %8.1f ms\n",
                time_ms(1, [&] { sink = refit(v, layout).lpp; }));
    std::printf("  modify + hydrostatics      %8.3f ms\n",
                time_ms(reps, [&] { sink = hydrostatics(modify(refit_parents, design)).volume; }));
    std::printf("  evaluate_design            %8.3f ms\n", time_ms(reps, [&] {
                  sink = evaluate_design(refit_parents, design, refit_ref).hydrostatics.volume;
                }));
  }
  return 0;
}
