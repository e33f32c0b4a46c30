// Surface evaluation speed of hullopt's kernel against OCCT's Geom_BSplineSurface on the same
// random rational surfaces, in the same run: points/s (D0) and point + first derivatives/s (D1).
// Usage: bench_nurbs_eval [evaluations per case, default 2000000]
#include <Geom_BSplineSurface.hxx>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "hullopt/nurbs/evaluate.hpp"
#include "occt_oracle.hpp"
#include "random_nurbs.hpp"

namespace {

namespace nurbs = hullopt::nurbs;

using hullopt::testing::occt_surface;

template <class F>
double rate(long n, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(n) / s;
}

struct Case {
  const char* name;
  int degree;  // 0: mixed degrees 1..5
  bool rational;
};

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 2000000;
  const Case cases[] = {{"bicubic, rational", 3, true},
                        {"bicubic, polynomial", 3, false},
                        {"mixed degrees 1-5, rational", 0, true}};
  std::printf("%ld evaluations per case, 16 random surfaces, uniform random (u, v)\n", n);
  std::printf("%-30s %14s %14s %7s %14s %14s %7s\n", "case", "ours D0/s", "OCCT D0/s", "ratio",
              "ours D1/s", "OCCT D1/s", "ratio");
  for (const Case& c : cases) {
    std::mt19937 rng(77);
    hullopt::testing::RandomSpec spec;
    spec.rational = c.rational;
    spec.max_extra_poles = 10;
    if (c.degree > 0) spec.min_degree = spec.max_degree = c.degree;
    std::vector<nurbs::Surface> surfaces;
    std::vector<Handle(Geom_BSplineSurface)> occt;
    for (int k = 0; k < 16; ++k) {
      surfaces.push_back(hullopt::testing::random_surface(rng, spec));
      occt.push_back(occt_surface(surfaces.back()));
    }
    // The same parameter stream for both sides.
    std::vector<double> us(static_cast<size_t>(n)), vs(static_cast<size_t>(n));
    std::uniform_real_distribution<double> t(0.0, 1.0);
    for (long i = 0; i < n; ++i) {
      const nurbs::Surface& s = surfaces[static_cast<size_t>(i % 16)];
      us[static_cast<size_t>(i)] = s.u_min() + t(rng) * (s.u_max() - s.u_min());
      vs[static_cast<size_t>(i)] = s.v_min() + t(rng) * (s.v_max() - s.v_min());
    }
    double sink = 0.0;
    const double ours_d0 = rate(n, [&] {
      for (long i = 0; i < n; ++i) {
        const size_t k = static_cast<size_t>(i);
        sink += nurbs::point(surfaces[k % 16], us[k], vs[k]).x();
      }
    });
    const double occt_d0 = rate(n, [&] {
      gp_Pnt p;
      for (long i = 0; i < n; ++i) {
        const size_t k = static_cast<size_t>(i);
        occt[k % 16]->D0(us[k], vs[k], p);
        sink += p.X();
      }
    });
    const double ours_d1 = rate(n, [&] {
      for (long i = 0; i < n; ++i) {
        const size_t k = static_cast<size_t>(i);
        const nurbs::SurfaceDerivatives d = nurbs::derivatives(surfaces[k % 16], us[k], vs[k], 1);
        sink += d.s.x() + d.su.y() + d.sv.z();
      }
    });
    const double occt_d1 = rate(n, [&] {
      gp_Pnt p;
      gp_Vec du, dv;
      for (long i = 0; i < n; ++i) {
        const size_t k = static_cast<size_t>(i);
        occt[k % 16]->D1(us[k], vs[k], p, du, dv);
        sink += p.X() + du.Y() + dv.Z();
      }
    });
    std::printf("%-30s %14.3e %14.3e %7.2f %14.3e %14.3e %7.2f\n", c.name, ours_d0, occt_d0,
                ours_d0 / occt_d0, ours_d1, occt_d1, ours_d1 / occt_d1);
    if (sink == 42.0) std::printf(" ");  // keeps the loops from being optimized away
  }
  return 0;
}
