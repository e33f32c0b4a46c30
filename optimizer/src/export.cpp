#include "hullopt/optimizer/export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "hullopt/optimizer/pareto.hpp"

namespace hullopt::opt {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string xml_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

void write_csv(const std::vector<StoredEvaluation>& evs, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  std::size_t nx = 0, nf = 0, ng = 0, nh = 0;
  for (const auto& r : evs) {
    nx = std::max(nx, r.e.x.size());
    nf = std::max(nf, r.e.out.f.size());
    ng = std::max(ng, r.e.out.g.size());
    nh = std::max(nh, r.e.out.h.size());
  }
  out << "id,generation,status";
  for (std::size_t i = 0; i < nx; ++i) out << ",x" << i;
  for (std::size_t i = 0; i < nf; ++i) out << ",f" << i;
  for (std::size_t i = 0; i < ng; ++i) out << ",g" << i;
  for (std::size_t i = 0; i < nh; ++i) out << ",h" << i;
  out << ",cv,wall_s,worker,started,finished,attempts,error,artifact\n";
  auto cells = [&](const Vec& v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out << ',' << (i < v.size() ? num(v[i]) : "");
  };
  for (const auto& r : evs) {
    out << r.id << ',' << r.generation << ',' << to_string(r.e.status);
    cells(r.e.x, nx);
    cells(r.e.out.f, nf);
    cells(r.e.out.g, ng);
    cells(r.e.out.h, nh);
    out << ',' << (r.e.ok() ? num(violation(r.e.out)) : "") << ',' << num(r.e.wall_s) << ','
        << r.e.worker << ',' << num(r.e.started) << ',' << num(r.e.finished) << ',' << r.e.attempts
        << ',' << csv_text(r.e.error) << ',' << csv_text(r.e.out.artifact) << '\n';
  }
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace

void write_evaluations_csv(const std::vector<StoredEvaluation>& evs, const std::string& path) {
  write_csv(evs, path);
}

std::vector<StoredEvaluation> pareto_set(const std::vector<StoredEvaluation>& evs) {
  std::vector<StoredEvaluation> feas;
  for (const auto& r : evs)
    if (r.e.ok() && violation(r.e.out) <= 0.0) feas.push_back(r);
  std::vector<Vec> f;
  for (const auto& r : feas) f.push_back(r.e.out.f);
  std::vector<StoredEvaluation> out;
  for (std::size_t i : non_dominated(f)) out.push_back(feas[i]);
  return out;
}

void write_pareto_csv(const std::vector<StoredEvaluation>& evs, const std::string& path) {
  write_csv(pareto_set(evs), path);
}

void write_front_svg(const std::vector<StoredEvaluation>& evs, const std::string& path,
                     const std::string& title) {
  std::vector<const StoredEvaluation*> pts;
  for (const auto& r : evs)
    if (r.e.ok()) {
      if (r.e.out.f.size() != 2)
        throw std::invalid_argument("front plot needs two objectives, the study has " +
                                    std::to_string(r.e.out.f.size()));
      pts.push_back(&r);
    }
  if (pts.empty()) throw std::invalid_argument("front plot: no successful evaluation to plot");
  auto front = pareto_set(evs);
  std::sort(front.begin(), front.end(),
            [](const auto& a, const auto& b) { return a.e.out.f[0] < b.e.out.f[0]; });
  // Axis ranges: the Pareto set and its neighbourhood matter more than far-off first guesses, so
  // the box is the front's box widened to include points up to twice its extent.
  double lo[2], hi[2];
  for (int k = 0; k < 2; ++k) {
    const auto& src = front.empty() ? std::vector<StoredEvaluation>{*pts[0]} : front;
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
    for (const auto& r : src) {
      lo[k] = std::min(lo[k], r.e.out.f[static_cast<std::size_t>(k)]);
      hi[k] = std::max(hi[k], r.e.out.f[static_cast<std::size_t>(k)]);
    }
    const double span = std::max(hi[k] - lo[k], 1e-12 + 1e-6 * std::abs(hi[k]));
    double all_hi = -std::numeric_limits<double>::infinity();
    for (const auto* r : pts) all_hi = std::max(all_hi, r->e.out.f[static_cast<std::size_t>(k)]);
    hi[k] = std::min(all_hi, lo[k] + 2.0 * span);
    if (!(hi[k] > lo[k])) hi[k] = lo[k] + span;
    const double pad = 0.05 * (hi[k] - lo[k]);
    lo[k] -= pad;
    hi[k] += pad;
  }
  const double W = 640, H = 480, L = 70, R = 20, T = 40, B = 50;
  auto sx = [&](double v) { return L + (v - lo[0]) / (hi[0] - lo[0]) * (W - L - R); };
  auto sy = [&](double v) { return H - B - (v - lo[1]) / (hi[1] - lo[1]) * (H - T - B); };
  int gmax = 0;
  for (const auto* r : pts) gmax = std::max(gmax, r->generation);

  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  char buf[256];
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">"
      << xml_text(title) << "</text>\n";
  out << "<defs><clipPath id=\"plot\"><rect x=\"" << L << "\" y=\"" << T << "\" width=\""
      << W - L - R << "\" height=\"" << H - T - B << "\"/></clipPath></defs>\n";
  out << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
      << H - T - B << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int i = 0; i <= 5; ++i) {
    const double vx = lo[0] + (hi[0] - lo[0]) * i / 5.0, vy = lo[1] + (hi[1] - lo[1]) * i / 5.0;
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.4g</text>\n", sx(vx),
                  H - B + 18, vx);
    out << buf;
    std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.4g</text>\n",
                  L - 6, sy(vy) + 4, vy);
    out << buf;
  }
  out << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
      << "\" text-anchor=\"middle\">f1</text>\n<text x=\"16\" y=\"" << (T + H - B) / 2
      << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << (T + H - B) / 2
      << ")\">f2</text>\n<g clip-path=\"url(#plot)\">\n";
  for (const auto* r : pts) {
    // Generation history: light grey for the first generation down to dark blue for the last.
    const double t = gmax > 0 ? static_cast<double>(r->generation) / gmax : 1.0;
    const int c = static_cast<int>(std::lround(200 - 170 * t));
    const double x = sx(r->e.out.f[0]), y = sy(r->e.out.f[1]);
    if (violation(r->e.out) > 0.0)
      std::snprintf(buf, sizeof buf,
                    "<path d=\"M%.1f %.1fl6 6m0 -6l-6 6\" stroke=\"rgb(%d,%d,%d)\"/>\n", x - 3,
                    y - 3, c, c, 255 - c / 3);
    else
      std::snprintf(buf, sizeof buf,
                    "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"rgb(%d,%d,%d)\"/>\n", x, y, c,
                    c, 255 - c / 3);
    out << buf;
  }
  if (!front.empty()) {
    out << "<polyline fill=\"none\" stroke=\"red\" points=\"";
    for (const auto& r : front) {
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", sx(r.e.out.f[0]), sy(r.e.out.f[1]));
      out << buf;
    }
    out << "\"/>\n";
    for (const auto& r : front) {
      std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"red\"/>\n",
                    sx(r.e.out.f[0]), sy(r.e.out.f[1]));
      out << buf;
    }
  }
  // The legend sits between the title and the plot box, where it covers no point.
  out << "</g>\n<text x=\"" << L << "\" y=\"" << T - 6 << "\" font-size=\"10\">red: Pareto set ("
      << front.size() << "); dots: " << pts.size()
      << " evaluations, light = early, dark = generation " << gmax
      << "; crosses: infeasible</text>\n</svg>\n";
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

}  // namespace hullopt::opt
