#include "hullopt/zigzag/manoeuvre.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hullopt::zigzag {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Steering gear: the rudder moves at a constant rate toward its command, so its angle is a known
// piecewise-linear function of time; the one kink per command is a step boundary.
struct SteeringGear {
  double rate = 0.0;  // rad/s
  double t0 = 0.0, delta0 = 0.0, target = 0.0;

  [[nodiscard]] double reach_time() const { return t0 + std::abs(target - delta0) / rate; }
  [[nodiscard]] double angle(double t) const {
    if (t >= reach_time()) return target;
    return delta0 + std::copysign(rate * (t - t0), target - delta0);
  }
  void command(double t, double new_target) {
    delta0 = angle(t);
    t0 = t;
    target = new_target;
  }
};

State add(const State& y, const StateRate& k, double h) {
  return {y.u + h * k.du,   y.v + h * k.dv,     y.r + h * k.dr,      y.x0 + h * k.dx0,
          y.y0 + h * k.dy0, y.psi + h * k.dpsi, y.dist + h * k.ddist};
}

// A watched quantity g = c_psi ψ + c_r r − level; the event is g passing from < 0 to >= 0.
struct Watch {
  double c_psi = 0.0, c_r = 0.0, level = 0.0;
  bool active = false;
  [[nodiscard]] double eval(const State& s) const { return c_psi * s.psi + c_r * s.r - level; }
};

// A kink of the force model: γ_R switches with the sign of β_R = β − l'_R r', C_2 with that of
// β_P = β − x'_P r'. Each is a step boundary, found like an event, so RK4 keeps its order.
struct Kink {
  double lever = 0.0;  // l'_R or x'_P
  double L = 0.0;
  [[nodiscard]] double eval(const State& s) const {
    return std::atan2(-s.v, s.u) - lever * s.r * L / std::hypot(s.u, s.v);
  }
};

class Simulation {
 public:
  Simulation(const Ship& ship, const SimOptions& opt, double default_t_max)
      : ship_(ship), opt_(opt) {
    validate(ship);
    U0_ = ship.approach_speed;
    n_ = opt.rpm ? *opt.rpm : equilibrium_rpm(ship, U0_);
    if (!(n_ > 0.0)) throw std::invalid_argument("propeller speed must be positive");
    dt_ = opt.dt > 0.0 ? opt.dt : ship.L / U0_ / 100.0;
    t_max_ = opt.t_max > 0.0 ? opt.t_max : default_t_max * ship.L / U0_;
    gear_.rate = ship.rudder_rate_deg_s * kDeg;
    if (ship.rudder.gamma_neg != ship.rudder.gamma_pos) kinks_.push_back({ship.rudder.l_R, ship.L});
    if (ship.propeller.C2_neg != ship.propeller.C2_pos) {
      kinks_.push_back({ship.propeller.x_P, ship.L});
    }
    y_.u = U0_;
    record_sample(true);
  }

  [[nodiscard]] double t() const { return t_; }
  [[nodiscard]] const State& state() const { return y_; }
  [[nodiscard]] double rudder() const { return gear_.angle(t_); }
  [[nodiscard]] double rpm() const { return n_; }
  [[nodiscard]] double U0() const { return U0_; }
  [[nodiscard]] bool time_left() const { return t_ < t_max_ && y_.u > 1e-3 * U0_; }
  void command_rudder(double target) { gear_.command(t_, target); }
  std::vector<Sample>& history() { return history_; }

  // Advances by one step, or to the earliest watched event or model kink inside it. Returns the
  // index of the watched event that ended the step, or -1.
  int step(const std::vector<Watch>& watches) {
    double h = std::min(dt_, t_max_ - t_);
    const double reach = gear_.reach_time();
    bool to_kink = false;
    if (reach > t_ && reach - t_ <= h) {
      h = reach - t_;
      to_kink = true;
    }
    State y1 = rk4(y_, t_, h);
    int fired = -1;
    double best_h = h;
    State best_y = y1;
    for (std::size_t i = 0; i < watches.size(); ++i) {
      const Watch& w = watches[i];
      if (!w.active) continue;
      const double g0 = w.eval(y_), g1 = w.eval(y1);
      if (!(g0 < 0.0 && g1 >= 0.0)) continue;
      State yc;
      const double hc = locate([&w](const State& s) { return w.eval(s); }, g0, g1, h, yc);
      if (fired < 0 || hc < best_h) {
        fired = static_cast<int>(i);
        best_h = hc;
        best_y = yc;
      }
    }
    bool kink_first = false;
    for (const Kink& k : kinks_) {
      const double g0 = k.eval(y_), g1 = k.eval(y1);
      if (!((g0 < 0.0 && g1 > 0.0) || (g0 > 0.0 && g1 < 0.0))) continue;
      const double sg = g0 < 0.0 ? 1.0 : -1.0;  // search for g passing upward
      State yc;
      const double hc =
          locate([&k, sg](const State& s) { return sg * k.eval(s); }, sg * g0, sg * g1, h, yc);
      if (hc < best_h) {
        fired = -1;
        kink_first = true;
        best_h = hc;
        best_y = yc;
      }
    }
    if (kink_first) to_kink = false;
    y_ = best_y;
    if (fired < 0 && to_kink) {
      t_ = reach;  // land exactly on the kink
    } else {
      t_ += best_h;
    }
    record_sample(fired >= 0);
    return fired;
  }

 private:
  State rk4(const State& y, double t, double h) const {
    const double dm = gear_.angle(t + 0.5 * h);
    const StateRate k1 = mmg_rates(ship_, y, gear_.angle(t), n_);
    const StateRate k2 = mmg_rates(ship_, add(y, k1, 0.5 * h), dm, n_);
    const StateRate k3 = mmg_rates(ship_, add(y, k2, 0.5 * h), dm, n_);
    const StateRate k4 = mmg_rates(ship_, add(y, k3, h), gear_.angle(t + h), n_);
    const double w = h / 6.0;
    return {y.u + w * (k1.du + 2.0 * (k2.du + k3.du) + k4.du),
            y.v + w * (k1.dv + 2.0 * (k2.dv + k3.dv) + k4.dv),
            y.r + w * (k1.dr + 2.0 * (k2.dr + k3.dr) + k4.dr),
            y.x0 + w * (k1.dx0 + 2.0 * (k2.dx0 + k3.dx0) + k4.dx0),
            y.y0 + w * (k1.dy0 + 2.0 * (k2.dy0 + k3.dy0) + k4.dy0),
            y.psi + w * (k1.dpsi + 2.0 * (k2.dpsi + k3.dpsi) + k4.dpsi),
            y.dist + w * (k1.ddist + 2.0 * (k2.ddist + k3.ddist) + k4.ddist)};
  }

  // Illinois (modified regula falsi) on the step length: the root of g(rk4(y, t, h')) in (0, h].
  template <class G>
  double locate(const G& g, double g0, double g1, double h, State& y_at) const {
    double a = 0.0, fa = g0, b = h, fb = g1;
    int last = 0;
    double c = b;
    y_at = rk4(y_, t_, b);
    for (int it = 0; it < 100; ++it) {
      c = (a * fb - b * fa) / (fb - fa);
      c = std::clamp(c, a, b);
      y_at = rk4(y_, t_, c);
      const double fc = g(y_at);
      if (fc == 0.0 || b - a <= 1e-13 * h) break;
      if (fc > 0.0) {
        b = c;
        fb = fc;
        if (last == +1) fa *= 0.5;
        last = +1;
      } else {
        a = c;
        fa = fc;
        if (last == -1) fb *= 0.5;
        last = -1;
      }
      if (b - a <= 1e-13 * h) {
        // Report the end of the bracket at which g >= 0, so the event has happened.
        c = b;
        y_at = rk4(y_, t_, c);
        break;
      }
    }
    return c;
  }

  void record_sample(bool force) {
    if (!opt_.record) return;
    if (!force && !history_.empty() && opt_.record_every > 0.0 &&
        t_ - history_.back().t < opt_.record_every) {
      return;
    }
    history_.push_back({t_, y_, gear_.angle(t_), n_});
  }

  const Ship& ship_;
  SimOptions opt_;
  double U0_ = 0.0, n_ = 0.0, dt_ = 0.0, t_max_ = 0.0;
  double t_ = 0.0;
  State y_;
  SteeringGear gear_;
  std::vector<Kink> kinks_;
  std::vector<Sample> history_;
};

std::string deg(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

Event make_event(const Simulation& sim, const char* what) {
  return {sim.t(), sim.state(), sim.rudder(), what};
}

}  // namespace

ZigzagResult zigzag(const Ship& ship, double delta_deg, double psi_deg, int first_side,
                    const SimOptions& opt) {
  if (!(delta_deg > 0.0 && delta_deg <= ship.rudder.max_angle_deg)) {
    throw std::invalid_argument("zigzag rudder angle must be in (0, " +
                                deg(ship.rudder.max_angle_deg) + "] deg");
  }
  if (!(psi_deg > 0.0 && psi_deg < 180.0)) {
    throw std::invalid_argument("zigzag heading angle must be in (0, 180) deg");
  }
  if (first_side != 1 && first_side != -1) {
    throw std::invalid_argument("zigzag first_side must be +1 or -1");
  }
  Simulation sim(ship, opt, 200.0);
  ZigzagResult res;
  res.delta_deg = delta_deg;
  res.psi_deg = psi_deg;
  res.first_side = first_side;
  res.rpm = sim.rpm();
  const double dc = delta_deg * kDeg, pc = psi_deg * kDeg;

  int side = first_side;  // side the rudder is commanded to
  sim.command_rudder(side * dc);
  // watches[0]: heading reaches side·ψ_c; watches[1]: heading extreme (side_old·r falls to 0).
  std::vector<Watch> watches(2);
  watches[0] = {static_cast<double>(side), 0.0, pc, true};
  int executes = 0, peaks = 0;
  while (sim.time_left() && peaks < 3) {
    const int e = sim.step(watches);
    if (e == 0) {
      ++executes;
      res.execute_times.push_back(sim.t());
      res.events.push_back(make_event(sim, "execute"));
      watches[1] = {0.0, -static_cast<double>(side), 0.0, true};
      side = -side;
      sim.command_rudder(side * dc);
      watches[0] = {static_cast<double>(side), 0.0, pc, true};
    } else if (e == 1) {
      const double over = -side * sim.state().psi - pc;  // beyond ψ_c on the previous side
      res.events.push_back(make_event(sim, "peak"));
      watches[1].active = false;
      ++peaks;
      if (peaks == 1) res.first_overshoot_deg = over / kDeg;
      if (peaks == 2) res.second_overshoot_deg = over / kDeg;
      if (peaks == 3) res.third_overshoot_deg = over / kDeg;
    }
  }
  res.complete = peaks >= 3 && executes >= 3;
  if (executes >= 1) {
    res.time_to_first_execute_s = res.execute_times[0];
    res.distance_to_first_execute_m = res.events.front().s.dist;
  }
  if (executes >= 2) res.time_to_second_execute_s = res.execute_times[1];
  if (executes >= 3) res.period_s = res.execute_times[2] - res.execute_times[0];
  res.history = std::move(sim.history());
  return res;
}

TurnResult turning_circle(const Ship& ship, double delta_deg, const SimOptions& opt) {
  if (!(std::abs(delta_deg) > 0.0 && std::abs(delta_deg) <= ship.rudder.max_angle_deg)) {
    throw std::invalid_argument("turning rudder angle must be non-zero and at most " +
                                deg(ship.rudder.max_angle_deg) + " deg");
  }
  Simulation sim(ship, opt, 300.0);
  TurnResult res;
  res.delta_deg = delta_deg;
  res.rpm = sim.rpm();
  const double side = delta_deg > 0.0 ? 1.0 : -1.0;
  sim.command_rudder(delta_deg * kDeg);
  const double levels[] = {90.0, 180.0, 360.0, 720.0};
  const char* names[] = {"heading 90", "heading 180", "heading 360", "heading 720"};
  std::vector<Watch> watches(1);
  std::size_t k = 0;
  watches[0] = {side, 0.0, levels[0] * kDeg, true};
  while (sim.time_left() && k < 4) {
    if (sim.step(watches) != 0) continue;
    const State& s = sim.state();
    res.events.push_back(make_event(sim, names[k]));
    if (k == 0) {
      res.advance_m = s.x0;
      res.transfer_m = side * s.y0;
      res.time_to_90_s = sim.t();
    } else if (k == 1) {
      res.tactical_diameter_m = side * s.y0;
      res.time_to_180_s = sim.t();
    } else if (k == 3) {
      const double U = std::hypot(s.u, s.v);
      res.steady_speed = U;
      res.speed_loss = 1.0 - U / sim.U0();
      res.steady_turning_rate_deg_s = std::abs(s.r) / kDeg;
      res.steady_diameter_m = 2.0 * U / std::abs(s.r);
      res.steady_drift_deg = side * std::atan2(-s.v, s.u) / kDeg;
    }
    ++k;
    if (k < 4) watches[0].level = levels[k] * kDeg;
  }
  res.complete = k == 4;
  res.history = std::move(sim.history());
  return res;
}

StraightResult straight_run(const Ship& ship, double duration_s, const SimOptions& opt) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("straight run duration must be positive");
  SimOptions o = opt;
  o.t_max = duration_s;
  Simulation sim(ship, o, 1.0);
  StraightResult res;
  res.rpm = sim.rpm();
  const std::vector<Watch> none;
  while (sim.time_left()) {
    sim.step(none);
    const State& s = sim.state();
    res.max_heading_drift_rad = std::max(res.max_heading_drift_rad, std::abs(s.psi));
    res.max_speed_change = std::max(res.max_speed_change, std::abs(s.u - sim.U0()));
    res.max_lateral_drift_m = std::max(res.max_lateral_drift_m, std::abs(s.y0));
  }
  res.duration_s = sim.t();
  res.history = std::move(sim.history());
  return res;
}

State constant_velocity_track(double u, double v, double r, double t) {
  State s{u, v, r, 0.0, 0.0, r * t, std::hypot(u, v) * t};
  if (std::abs(r * t) < 1e-9) {
    s.x0 = u * t;
    s.y0 = v * t;
    return s;
  }
  const double sn = std::sin(r * t), cs = std::cos(r * t);
  s.x0 = (u * sn + v * (cs - 1.0)) / r;
  s.y0 = (u * (1.0 - cs) + v * sn) / r;
  return s;
}

}  // namespace hullopt::zigzag
