// Time of one design evaluation's geometry, as a study runs it thousands of times: blend of the
// generated V and U parents, section shift, hydrostatics of the result; and the pieces; then the
// same on the compatible-refit layout. First, the study's own path on the committed parents
// (examples/hulls/tanker_v|u.igs read as the study reads them): evaluate_design with the reference
// built as app/src/study/pipeline.cpp builds it, per design over the (T, dCp, dLp) box.
//   bench_modify                 timings
//   bench_modify --dump FILE     every hydrostatic quantity, constraint and a pole checksum of the
//                                box's designs at 17 digits (to compare two builds' results)
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/blend.hpp"
#include "hullopt/nurbs/frame.hpp"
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

// Median over `reps` runs of the CPU time of one call, in milliseconds.
double median_ms(int reps, const std::function<void()>& f) {
  f();
  std::vector<double> t;
  for (int k = 0; k < reps; ++k)
    t.push_back([&] {
      timespec a{}, b{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &a);
      f();
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &b);
      return 1e3 * static_cast<double>(b.tv_sec - a.tv_sec) +
             1e-6 * static_cast<double>(b.tv_nsec - a.tv_nsec);
    }());
  std::nth_element(t.begin(), t.begin() + static_cast<long>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

// A parent written by hullopt, read as app::load_hull reads it: the ship frame, Lpp and the draft
// from the file's start-section record.
HullSurface read_parent(const std::filesystem::path& file) {
  hullopt::iges::IgesModel model = hullopt::iges::read_iges(file);
  const std::string tag = "hullopt ship-frame lpp=";
  const size_t at = model.description.find(tag);
  if (at == std::string::npos) throw std::runtime_error(file.string() + ": no ship-frame record");
  double lpp = 0.0, draft = 0.0;
  if (std::sscanf(model.description.c_str() + at + tag.size(), "%lf draft=%lf", &lpp, &draft) != 2)
    throw std::runtime_error(file.string() + ": bad ship-frame record");
  FrameOptions f;
  f.axes = "x,y,z";
  f.lpp = lpp;
  f.ap = lpp;
  f.waterline = 0.0;
  FrameReport report;
  HullSurface h = to_ship_frame(std::move(model.patches), f, report);
  h.draft = draft;
  return h;
}

// The study's designs: T in {0, 0.25, 0.5, 0.75, 1} x dCp, dLp in {-1, -0.5, 0, 0.5, 1}.
std::vector<Design> box() {
  std::vector<Design> d;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 4; ++b)
      for (int c = 0; c <= 4; ++c) d.push_back({0.25 * a, -1.0 + 0.5 * b, -1.0 + 0.5 * c});
  return d;
}

void dump(const Parents& parents, const Reference& ref, const char* file) {
  std::FILE* out = std::fopen(file, "w");
  if (!out) throw std::runtime_error(std::string("cannot write ") + file);
  for (const Design& d : box()) {
    const DesignEvaluation e = evaluate_design(parents, d, ref);
    std::fprintf(out, "design %.2f %.2f %.2f rejected '%s'\n", d.t, d.dcp, d.dlp,
                 e.rejected.c_str());
    const Hydrostatics& h = e.hydrostatics;
    const double q[] = {h.volume,
                        h.wetted_surface,
                        h.lcb,
                        h.kb,
                        h.beam,
                        h.midship_area,
                        h.waterplane_area,
                        h.lcf,
                        h.cb,
                        h.cm,
                        h.cp,
                        h.cwp,
                        h.cp_aft,
                        h.cp_fwd,
                        h.cwp_aft,
                        h.cwp_fwd,
                        h.pmb_x_fwd,
                        h.pmb_x_aft,
                        e.constraints.displacement,
                        e.constraints.main_dimensions,
                        e.constraints.section_order};
    for (const double v : q) std::fprintf(out, " %.17g", v);
    std::fprintf(out, "\n");
    if (e.hull) {
      // Every pole, so a changed surface shows.
      for (const Patch& p : e.hull->patches) {
        double sx = 0.0, sy = 0.0, sz = 0.0, wx = 0.0;
        int k = 0;
        for (const Point3& q3 : p.surface.poles) {
          sx += q3.x();
          sy += q3.y();
          sz += q3.z();
          wx += (++k) * q3.x();
        }
        std::fprintf(out, " poles %zu %.17g %.17g %.17g %.17g\n", p.surface.poles.size(), sx, sy,
                     sz, wx);
      }
    }
  }
  std::fclose(out);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path hulls = std::filesystem::path(HULLOPT_SOURCE_DIR) / "examples/hulls";
  const HullSurface fv = read_parent(hulls / "tanker_v.igs"),
                    fu = read_parent(hulls / "tanker_u.igs");
  const Parents file_parents{&fv, &fu};
  if (argc == 3 && std::strcmp(argv[1], "--dump") == 0) {
    dump(file_parents, make_reference(fv), argv[2]);
    return 0;
  }
  {
    const Design d{0.4, 0.6, -0.5};
    volatile double sink = 0.0;
    const int reps = 15;
    std::printf(
        "study path on examples/hulls/tanker_v|u.igs (%d x %d poles), median CPU time of %d "
        "runs:\n",
        fv.patches[0].surface.count_u, fv.patches[0].surface.count_v, reps);
    std::printf("  make_reference (per design in pipeline.cpp) %8.3f ms\n",
                median_ms(reps, [&] { sink = make_reference(fv).volume; }));
    const Reference ref = make_reference(fv);
    std::printf("  modify + hydrostatics (T 0.4 dCp 0.6 dLp -0.5) %8.3f ms\n",
                median_ms(reps, [&] { sink = hydrostatics(modify(file_parents, d)).volume; }));
    std::printf("  evaluate_design                             %8.3f ms\n", median_ms(reps, [&] {
                  sink = evaluate_design(file_parents, d, ref).hydrostatics.volume;
                }));
    std::printf("  study step (make_reference + evaluate_design) %8.3f ms\n", median_ms(reps, [&] {
                  sink = evaluate_design(file_parents, d, make_reference(fv)).hydrostatics.volume;
                }));
    // What pipeline.cpp runs per design now: the reference from the parents' hydrostatics, which
    // load_parents computed once (main_dimensions is the only per-design part of it).
    const Hydrostatics hfv = hydrostatics(fv);
    std::printf("  study step (reference from stored hydrostatics + evaluate_design) %8.3f ms\n",
                median_ms(reps, [&] {
                  const Reference r{main_dimensions(fv, hfv), hfv.volume};
                  sink = evaluate_design(file_parents, d, r).hydrostatics.volume;
                }));
    std::vector<double> per;
    for (const Design& b : box())
      per.push_back(
          median_ms(3, [&] { sink = evaluate_design(file_parents, b, ref).hydrostatics.volume; }));
    std::sort(per.begin(), per.end());
    std::printf("  evaluate_design over the 5 x 5 x 5 box: median %.3f ms, max %.3f ms\n",
                per[per.size() / 2], per.back());
    if (argc == 2 && std::strcmp(argv[1], "--study-only") == 0) return 0;
  }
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
