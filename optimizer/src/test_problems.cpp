#include "hullopt/optimizer/test_problems.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hullopt::opt {
namespace {

constexpr double kPi = std::numbers::pi;

double zdt_g(std::span<const double> x) {
  double s = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) s += x[i];
  return 1.0 + 9.0 * s / static_cast<double>(x.size() - 1);
}

Problem box(std::string name, std::size_t dim, double lo, double hi, std::size_t n_obj) {
  Problem p;
  p.name = std::move(name);
  p.lower.assign(dim, lo);
  p.upper.assign(dim, hi);
  p.n_obj = n_obj;
  return p;
}

Problem zdt(const std::string& name, int which, std::size_t dim) {
  Problem p = box(name, dim, 0.0, 1.0, 2);
  if (which == 4)
    for (std::size_t i = 1; i < dim; ++i) {
      p.lower[i] = -5.0;
      p.upper[i] = 5.0;
    }
  p.evaluate = [which](std::span<const double> x, const EvalContext&) {
    const double n = static_cast<double>(x.size());
    double f1 = x[0];
    double g = 0.0;
    double f2 = 0.0;
    switch (which) {
      case 1:
        g = zdt_g(x);
        f2 = g * (1.0 - std::sqrt(f1 / g));
        break;
      case 2:
        g = zdt_g(x);
        f2 = g * (1.0 - (f1 / g) * (f1 / g));
        break;
      case 3:
        g = zdt_g(x);
        f2 = g * (1.0 - std::sqrt(f1 / g) - f1 / g * std::sin(10.0 * kPi * f1));
        break;
      case 4: {
        g = 1.0 + 10.0 * (n - 1.0);
        for (std::size_t i = 1; i < x.size(); ++i)
          g += x[i] * x[i] - 10.0 * std::cos(4.0 * kPi * x[i]);
        f2 = g * (1.0 - std::sqrt(f1 / g));
        break;
      }
      default: {  // 6
        f1 = 1.0 - std::exp(-4.0 * x[0]) * std::pow(std::sin(6.0 * kPi * x[0]), 6);
        double s = 0.0;
        for (std::size_t i = 1; i < x.size(); ++i) s += x[i];
        g = 1.0 + 9.0 * std::pow(s / (n - 1.0), 0.25);
        f2 = g * (1.0 - (f1 / g) * (f1 / g));
      }
    }
    return Outcome{{f1, f2}, {}, {}, {}};
  };
  return p;
}

void need_dim(const std::string& name, std::size_t dim, std::size_t want) {
  if (dim != 0 && dim != want)
    throw std::invalid_argument("test problem '" + name + "' has " + std::to_string(want) +
                                " variables, --dim " + std::to_string(dim) + " does not fit");
}

}  // namespace

std::vector<std::string> test_problem_names() {
  return {"zdt1",      "zdt2",   "zdt3", "zdt4",       "zdt6",         "t1",  "t6",
          "binh-korn", "tanaka", "osy",  "rosenbrock", "rosenbrock-c", "hs71"};
}

Problem make_test_problem(const std::string& name, std::size_t dim) {
  const std::size_t zdt_min = 2;
  auto zdt_dim = [&](std::size_t usual) {
    const std::size_t d = dim == 0 ? usual : dim;
    if (d < zdt_min)
      throw std::invalid_argument("test problem '" + name + "' needs --dim >= 2, got " +
                                  std::to_string(d));
    return d;
  };
  if (name == "zdt1") return zdt(name, 1, zdt_dim(30));
  if (name == "zdt2") return zdt(name, 2, zdt_dim(30));
  if (name == "zdt3") return zdt(name, 3, zdt_dim(30));
  if (name == "zdt4") return zdt(name, 4, zdt_dim(10));
  if (name == "zdt6") return zdt(name, 6, zdt_dim(10));
  if (name == "t1") {
    need_dim(name, dim, 2);
    return zdt(name, 1, 2);
  }
  if (name == "t6") {
    need_dim(name, dim, 30);
    return zdt(name, 3, 30);
  }
  if (name == "binh-korn") {
    need_dim(name, dim, 2);
    Problem p = box(name, 2, 0.0, 5.0, 2);
    p.upper[1] = 3.0;
    p.n_ineq = 2;
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      const double a = x[0], b = x[1];
      return Outcome{
          {4 * a * a + 4 * b * b, (a - 5) * (a - 5) + (b - 5) * (b - 5)},
          {(a - 5) * (a - 5) + b * b - 25.0, 7.7 - (a - 8) * (a - 8) - (b + 3) * (b + 3)},
          {},
          {}};
    };
    return p;
  }
  if (name == "tanaka") {
    need_dim(name, dim, 2);
    Problem p = box(name, 2, 1e-12, kPi, 2);  // x = 0 makes atan(x1/x2) undefined
    p.n_ineq = 2;
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      const double a = x[0], b = x[1];
      const double c1 = a * a + b * b - 1.0 - 0.1 * std::cos(16.0 * std::atan(a / b));
      const double c2 = (a - 0.5) * (a - 0.5) + (b - 0.5) * (b - 0.5) - 0.5;
      return Outcome{{a, b}, {-c1, c2}, {}, {}};
    };
    return p;
  }
  if (name == "osy") {
    need_dim(name, dim, 6);
    Problem p = box(name, 6, 0.0, 10.0, 2);
    p.lower = {0, 0, 1, 0, 1, 0};
    p.upper = {10, 10, 5, 6, 5, 10};
    p.n_ineq = 6;
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      auto sq = [](double v) { return v * v; };
      const double f1 =
          -(25 * sq(x[0] - 2) + sq(x[1] - 2) + sq(x[2] - 1) + sq(x[3] - 4) + sq(x[4] - 1));
      double f2 = 0.0;
      for (double v : x) f2 += v * v;
      // The usual C_k(x) >= 0, as g = -C <= 0.
      Vec g = {-(x[0] + x[1] - 2),     -(6 - x[0] - x[1]),         -(2 - x[1] + x[0]),
               -(2 - x[0] + 3 * x[1]), -(4 - sq(x[2] - 3) - x[3]), -(sq(x[4] - 3) + x[5] - 4)};
      return Outcome{{f1, f2}, g, {}, {}};
    };
    return p;
  }
  if (name == "rosenbrock") {
    const std::size_t d = dim == 0 ? 2 : dim;
    if (d < 2) throw std::invalid_argument("test problem 'rosenbrock' needs --dim >= 2");
    Problem p = box(name, d, -2.0, 2.0, 1);
    p.x0 = Vec(d, -1.2);
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      double f = 0.0;
      for (std::size_t i = 0; i + 1 < x.size(); ++i)
        f += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1 - x[i]) * (1 - x[i]);
      return Outcome{{f}, {}, {}, {}};
    };
    return p;
  }
  if (name == "rosenbrock-c") {  // on the disk x^2 + y^2 <= 2: minimum 0 at (1, 1), active
    need_dim(name, dim, 2);
    Problem p = box(name, 2, -1.5, 1.5, 1);
    p.n_ineq = 1;
    p.x0 = Vec{-1.2, 1.0};
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      const double a = x[0], b = x[1];
      const double f = (1 - a) * (1 - a) + 100 * (b - a * a) * (b - a * a);
      return Outcome{{f}, {a * a + b * b - 2.0}, {}, {}};
    };
    return p;
  }
  if (name == "hs71") {
    need_dim(name, dim, 4);
    Problem p = box(name, 4, 1.0, 5.0, 1);
    p.n_ineq = 1;
    p.n_eq = 1;
    p.x0 = Vec{1, 5, 5, 1};
    p.evaluate = [](std::span<const double> x, const EvalContext&) {
      const double f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
      return Outcome{{f},
                     {25.0 - x[0] * x[1] * x[2] * x[3]},
                     {x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] - 40.0},
                     {}};
    };
    return p;
  }
  std::string known;
  for (const auto& n : test_problem_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown test problem '" + name + "' (known: " + known + ")");
}

std::vector<Vec> analytic_front(const std::string& name, std::size_t n) {
  std::vector<Vec> out;
  if (n < 2) return out;
  auto spread = [&](double a, double b, auto f2) {
    for (std::size_t i = 0; i < n; ++i) {
      const double f1 = a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
      out.push_back({f1, f2(f1)});
    }
  };
  if (name == "zdt1" || name == "zdt4" || name == "t1") {
    spread(0.0, 1.0, [](double f1) { return 1.0 - std::sqrt(f1); });
  } else if (name == "zdt2") {
    spread(0.0, 1.0, [](double f1) { return 1.0 - f1 * f1; });
  } else if (name == "zdt6") {
    // f1 = 1 - exp(-4 x1) sin^6(6 pi x1) reaches down to this value on [0, 1].
    spread(0.2807753191, 1.0, [](double f1) { return 1.0 - f1 * f1; });
  } else if (name == "zdt3" || name == "t6") {
    // The five pieces of the front: where f2(f1) is non-dominated on g = 1.
    const double pieces[5][2] = {{0.0, 0.0830015349},
                                 {0.1822287280, 0.2577623634},
                                 {0.4093136748, 0.4538821041},
                                 {0.6183967944, 0.6525117038},
                                 {0.8233317983, 0.8518328654}};
    double total = 0.0;
    for (const auto& pc : pieces) total += pc[1] - pc[0];
    for (const auto& pc : pieces) {
      const auto k = static_cast<std::size_t>(
          std::max(2.0, std::round(static_cast<double>(n) * (pc[1] - pc[0]) / total)));
      for (std::size_t i = 0; i < k; ++i) {
        const double f1 =
            pc[0] + (pc[1] - pc[0]) * static_cast<double>(i) / static_cast<double>(k - 1);
        out.push_back({f1, 1.0 - std::sqrt(f1) - f1 * std::sin(10.0 * kPi * f1)});
      }
    }
  }
  return out;
}

std::optional<Vec> hypervolume_reference(const std::string& name) {
  if (name.rfind("zdt", 0) == 0 || name == "t1" || name == "t6") return Vec{1.1, 1.1};
  if (name == "binh-korn") return Vec{140.0, 50.0};
  if (name == "tanaka") return Vec{1.1, 1.1};
  if (name == "osy") return Vec{0.0, 80.0};
  return std::nullopt;
}

}  // namespace hullopt::opt
