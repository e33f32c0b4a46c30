// hullopt zigzag …: MMG manoeuvring simulation (zigzag, turning circle, straight run) of a built-in
// ship, a TOML ship file or an IGES hull; prints the results and the IMO MSC.137(76) criteria, and
// writes the time history (CSV) and plots (SVG) to an output folder.
//
// --hull HULL.igs: the hull is read and mapped into the ship frame by app::load_hull (same options
// as `hullopt hull`), its hydrostatics computed by nurbs::hydrostatics, mapped to a
// zigzag::HullForm by zigzag::hull_form_from_hydrostatics, and the ship built by
// zigzag::ship_from_hull_form with KVLCC2 as the reference for the data a bare hull lacks.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <cctype>
#include <optional>
#include <string_view>
#include <sstream>
#include <string>
#include <vector>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/nurbs/hull.hpp"
#include "hullopt/zigzag/imo.hpp"
#include "hullopt/zigzag/kijima.hpp"
#include "hullopt/zigzag/manoeuvre.hpp"
#include "hullopt/zigzag/toml_ship.hpp"

namespace hullopt::app {

namespace zz = hullopt::zigzag;

static_assert(zz::HydrostaticsLike<nurbs::Hydrostatics>,
              "zigzag::hull_form_from_hydrostatics must accept nurbs::Hydrostatics");

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

struct TestSpec {
  enum Kind { zigzag, turn, straight } kind = zigzag;
  double delta_deg = 10.0, psi_deg = 10.0;
  double seconds = 0.0;  // straight run; 0: 100 L/U0
  std::string text = "10/10";
};

// A non-negative decimal number filling the whole (trimmed) text, or nothing.
std::optional<double> number(std::string_view text, bool allow_sign = false) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  size_t k = 0;
  if (allow_sign && (text[0] == '+' || text[0] == '-')) ++k;
  bool digits = false, dot = false;
  for (; k < text.size(); ++k) {
    if (std::isdigit(static_cast<unsigned char>(text[k]))) {
      digits = true;
    } else if (text[k] == '.' && !dot && digits) {
      dot = true;
    } else {
      return std::nullopt;
    }
  }
  if (!digits) return std::nullopt;
  return std::stod(std::string(text));
}

TestSpec parse_test(const std::string& s) {
  TestSpec t;
  t.text = s;
  const std::string_view v(s);
  const auto trimmed_starts = [&](std::string_view word) {
    size_t k = v.find_first_not_of(" \t");
    return k != std::string_view::npos && v.substr(k, word.size()) == word ? k + word.size() : std::string_view::npos;
  };
  if (const size_t slash = v.find('/'); slash != std::string_view::npos) {
    const auto d = number(v.substr(0, slash)), p = number(v.substr(slash + 1));
    if (d && p) {
      t.kind = TestSpec::zigzag;
      t.delta_deg = *d;
      t.psi_deg = *p;
      if (t.delta_deg <= 0.0 || t.psi_deg <= 0.0)
        throw UserError("--test '" + s + "': zigzag angles must be positive, e.g. 10/10");
      return t;
    }
  } else if (const size_t after = trimmed_starts("turn"); after != std::string_view::npos) {
    const size_t colon = v.find(':', after);
    if (colon != std::string_view::npos && v.substr(after, colon - after).find_first_not_of(" \t") == std::string_view::npos) {
      if (const auto d = number(v.substr(colon + 1), true)) {
        t.kind = TestSpec::turn;
        t.delta_deg = *d;
        if (t.delta_deg == 0.0) throw UserError("--test '" + s + "': turning needs a rudder angle");
        return t;
      }
    }
  } else if (const size_t after2 = trimmed_starts("straight"); after2 != std::string_view::npos) {
    const std::string_view rest = v.substr(after2);
    if (rest.find_first_not_of(" \t") == std::string_view::npos) {
      t.kind = TestSpec::straight;
      return t;
    }
    const size_t colon = rest.find(':');
    if (colon != std::string_view::npos && rest.substr(0, colon).find_first_not_of(" \t") == std::string_view::npos) {
      if (const auto secs = number(rest.substr(colon + 1))) {
        t.kind = TestSpec::straight;
        t.seconds = *secs;
        return t;
      }
    }
  }
  throw UserError("--test '" + s +
                  "': expected a zigzag δ/ψ (10/10, 20/20, ...), turn:ANGLE (turn:35) or "
                  "straight[:SECONDS]");
}

zz::Ship load_ship(const std::string& spec) {
  const std::filesystem::path p(spec);
  const bool looks_like_file = p.has_extension() || spec.find('/') != std::string::npos;
  try {
    if (looks_like_file || std::filesystem::exists(p)) return zz::read_ship_file(p);
    return zz::builtin_ship(spec);
  } catch (const zz::ShipFileError& e) {
    throw UserError(std::string("--ship: ") + e.what());
  }
}

zz::Ship ship_from_hull(const std::string& file, const HullOptions& options) {
  const LoadedHull loaded = load_hull(file, options);
  const nurbs::Hydrostatics h = nurbs::hydrostatics(loaded.hull);
  const zz::HullForm form = zz::hull_form_from_hydrostatics(h);
  try {
    const std::string name = loaded.hull.name.empty() ? file : loaded.hull.name;
    zz::Ship ship = zz::ship_from_hull_form(form, zz::kvlcc2(), name);
    ship.notes.insert(ship.notes.begin(),
                      "hull " + file + ": hydrostatics L " + std::to_string(h.lpp) + " m, B " +
                          std::to_string(h.beam) + " m, T " + std::to_string(h.draft) + " m, Cb " +
                          std::to_string(h.cb) + ", Cp_aft " + std::to_string(h.cp_aft) +
                          ", Cwp_aft " + std::to_string(h.cwp_aft));
    return ship;
  } catch (const std::invalid_argument& e) {
    throw UserError("--hull " + file + ": " + e.what());
  }
}

// ---- SVG line plots --------------------------------------------------------------------------

struct Series {
  std::string name, colour;
  std::vector<double> x, y;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&')
      o += "&amp;";
    else if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

double nice_step(double span) {
  const double raw = span / 6.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

void write_svg(const std::filesystem::path& file, const std::string& title,
               const std::string& xlabel, const std::string& ylabel,
               const std::vector<Series>& series, bool equal_aspect) {
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Series& s : series) {
    for (double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
    for (double v : s.y) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (!(x1 > x0)) x1 = x0 + 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  const double W = 800, H = 520, ml = 70, mr = 20, mt = 40, mb = 55;
  double pw = W - ml - mr, ph = H - mt - mb;
  if (equal_aspect) {
    const double sx = pw / (x1 - x0), sy = ph / (y1 - y0), sc = std::min(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * pw / sc;
    x1 = cx + 0.5 * pw / sc;
    y0 = cy - 0.5 * ph / sc;
    y1 = cy + 0.5 * ph / sc;
  }
  auto X = [&](double v) { return ml + (v - x0) / (x1 - x0) * pw; };
  auto Y = [&](double v) { return mt + (y1 - v) / (y1 - y0) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
       "fill=\"white\"/>\n<text x=\""
    << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << xml_escape(title)
    << "</text>\n";
  const double xs = nice_step(x1 - x0), ys = nice_step(y1 - y0);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-9 * xs; v += xs) {
    o << "<line x1=\"" << X(v) << "\" y1=\"" << mt << "\" x2=\"" << X(v) << "\" y2=\"" << mt + ph
      << "\" stroke=\"#ddd\"/><text x=\"" << X(v) << "\" y=\"" << mt + ph + 16
      << "\" text-anchor=\"middle\">" << fmt(std::abs(v) < 1e-12 * xs ? 0.0 : v) << "</text>\n";
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-9 * ys; v += ys) {
    o << "<line x1=\"" << ml << "\" y1=\"" << Y(v) << "\" x2=\"" << ml + pw << "\" y2=\"" << Y(v)
      << "\" stroke=\"#ddd\"/><text x=\"" << ml - 6 << "\" y=\"" << Y(v) + 4
      << "\" text-anchor=\"end\">" << fmt(std::abs(v) < 1e-12 * ys ? 0.0 : v) << "</text>\n";
  }
  o << "<rect x=\"" << ml << "\" y=\"" << mt << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  o << "<text x=\"" << ml + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << xlabel
    << "</text>\n<text transform=\"translate(18," << mt + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << ylabel << "</text>\n";
  int k = 0;
  for (const Series& s : series) {
    o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.5\" points=\"";
    for (std::size_t i = 0; i < s.x.size(); ++i) o << X(s.x[i]) << ',' << Y(s.y[i]) << ' ';
    o << "\"/>\n<text x=\"" << ml + 10 << "\" y=\"" << mt + 16 + 16 * k << "\" fill=\"" << s.colour
      << "\">" << xml_escape(s.name) << "</text>\n";
    ++k;
  }
  o << "</svg>\n";
  std::ofstream f(file);
  f << o.str();
  if (!f) throw UserError("cannot write " + file.string());
}

void write_outputs(const std::filesystem::path& dir, const zz::Ship& ship,
                   const std::vector<zz::Sample>& h, const std::string& test,
                   std::vector<std::string>& files) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UserError("-o " + dir.string() + ": cannot create the folder: " + ec.message());
  const auto csv = dir / "history.csv";
  {
    std::ofstream f(csv);
    f << "t_s,x0_m,y0_m,psi_deg,u_m_s,v_m_s,r_deg_s,delta_deg,n_rps\n";
    char line[256];
    for (const zz::Sample& p : h) {
      std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", p.t,
                    p.s.x0, p.s.y0, p.s.psi * kRadToDeg, p.s.u, p.s.v, p.s.r * kRadToDeg,
                    p.delta * kRadToDeg, p.n);
      f << line;
    }
    if (!f) throw UserError("cannot write " + csv.string());
  }
  files.push_back(csv.string());
  Series psi{"heading ψ (deg)", "#1f4e9c", {}, {}}, del{"rudder δ (deg)", "#c0392b", {}, {}};
  Series track{"track of midship (x0 up, y0 right)", "#1f4e9c", {}, {}};
  for (const zz::Sample& p : h) {
    psi.x.push_back(p.t);
    psi.y.push_back(p.s.psi * kRadToDeg);
    del.x.push_back(p.t);
    del.y.push_back(p.delta * kRadToDeg);
    track.x.push_back(p.s.y0 / ship.L);
    track.y.push_back(p.s.x0 / ship.L);
  }
  const auto svg1 = dir / "heading_rudder.svg";
  write_svg(svg1, ship.name + ": " + test, "t (s)", "angle (deg)", {psi, del}, false);
  files.push_back(svg1.string());
  const auto svg2 = dir / "track.svg";
  write_svg(svg2, ship.name + ": " + test + ", track", "y0 / L", "x0 / L", {track}, true);
  files.push_back(svg2.string());
}

nlohmann::json criteria_json(const std::vector<zz::Criterion>& c, bool& all_pass) {
  nlohmann::json j = nlohmann::json::object();
  all_pass = true;
  for (const zz::Criterion& k : c) {
    std::string key;  // "10/10 first overshoot" -> "10_10_first_overshoot"
    for (char ch : k.name) {
      if (std::isalnum(static_cast<unsigned char>(ch))) {
        key += ch;
      } else if (!key.empty() && key.back() != '_') {
        key += '_';
      }
    }
    while (!key.empty() && key.back() == '_') key.pop_back();
    j[key] = {{"name", k.name},
              {"value", k.value},
              {"limit", k.limit},
              {"unit", k.unit},
              {"pass", k.pass}};
    all_pass = all_pass && k.pass;
  }
  return j;
}

void print_criteria(const std::vector<zz::Criterion>& c) {
  if (c.empty()) {
    std::printf("IMO MSC.137(76): no criterion applies to this test\n");
    return;
  }
  for (const zz::Criterion& k : c) {
    std::printf("IMO %-28s %8.3f %s (limit %.3f %s)  %s\n", k.name.c_str(), k.value, k.unit.c_str(),
                k.limit, k.unit.c_str(), k.pass ? "pass" : "FAIL");
  }
}

struct Options {
  std::string ship = "kvlcc2";
  std::string hull;  // IGES file; replaces --ship
  HullOptions hull_options;
  std::string test = "10/10";
  bool port_first = false;
  bool json = false;
  bool symmetric = false;
  std::string out;
  std::string save_ship;  // write the ship actually simulated as a TOML file
  double dt = 0.0;
  std::optional<double> wp0, tp;
};

void run(const Options& o) {
  const TestSpec spec = parse_test(o.test);
  zz::Ship ship = o.hull.empty() ? load_ship(o.ship) : ship_from_hull(o.hull, o.hull_options);
  if (o.wp0.has_value() != o.tp.has_value()) {
    throw UserError("--wp0 and --tp go together (both from one self-propulsion result)");
  }
  if (o.wp0) {
    try {
      ship = zz::with_self_propulsion(ship, *o.wp0, *o.tp, "the command line (--wp0, --tp)");
    } catch (const std::invalid_argument& e) {
      throw UserError(e.what());
    }
  }
  if (o.symmetric) ship = zz::without_asymmetry(ship);
  if (!o.save_ship.empty()) {
    std::ofstream f(o.save_ship);
    f << zz::to_toml(ship);
    if (!f) throw UserError("--save-ship " + o.save_ship + ": cannot write the file");
  }
  if (o.dt < 0.0) throw UserError("--dt must be positive");
  zz::SimOptions so;
  so.dt = o.dt;
  so.record = !o.out.empty();
  const int side = o.port_first ? -1 : +1;

  nlohmann::json j;
  j["ship"] = ship.name;
  j["test"] = spec.text;
  j["particulars"] = {{"L_m", ship.L},        {"B_m", ship.B},
                      {"d_m", ship.d},        {"volume_m3", ship.volume},
                      {"x_G_m", ship.x_G},    {"scale", ship.scale},
                      {"Y_v", ship.hull.Y_v}, {"Y_R", ship.hull.Y_R},
                      {"N_v", ship.hull.N_v}, {"N_R", ship.hull.N_R}};
  j["approach_speed_m_s"] = ship.approach_speed;
  j["dt_s"] = o.dt > 0.0 ? o.dt : ship.L / ship.approach_speed / 100.0;
  j["notes"] = ship.notes;
  std::vector<zz::Sample> history;
  std::vector<zz::Criterion> crit;
  std::string human;
  char b[512];
  try {
    if (spec.kind == TestSpec::zigzag) {
      const zz::ZigzagResult z = zz::zigzag(ship, spec.delta_deg, spec.psi_deg, side, so);
      crit = zz::imo_criteria(ship, z);
      j["first_side"] = side > 0 ? "starboard" : "port";
      j["complete"] = z.complete;
      j["propeller_rps"] = z.rpm;
      j["first_overshoot_deg"] = z.first_overshoot_deg;
      j["second_overshoot_deg"] = z.second_overshoot_deg;
      j["third_overshoot_deg"] = z.third_overshoot_deg;
      j["time_to_first_execute_s"] = z.time_to_first_execute_s;
      j["time_to_second_execute_s"] = z.time_to_second_execute_s;
      j["distance_to_first_execute_m"] = z.distance_to_first_execute_m;
      j["period_s"] = z.period_s;
      j["execute_times_s"] = z.execute_times;
      std::snprintf(b, sizeof b,
                    "%s zigzag, rudder first to %s, n = %.4f rps%s\n"
                    "first overshoot      %8.3f deg\nsecond overshoot     %8.3f deg\n"
                    "third overshoot      %8.3f deg\ntime to 1st execute  %8.3f s\n"
                    "period               %8.3f s\n",
                    spec.text.c_str(), side > 0 ? "starboard" : "port", z.rpm,
                    z.complete ? "" : " (INCOMPLETE: stopped before the third reversal)",
                    z.first_overshoot_deg, z.second_overshoot_deg, z.third_overshoot_deg,
                    z.time_to_first_execute_s, z.period_s);
      human = b;
      history = z.history;
    } else if (spec.kind == TestSpec::turn) {
      const double delta = o.port_first ? -std::abs(spec.delta_deg) : spec.delta_deg;
      const zz::TurnResult t = zz::turning_circle(ship, delta, so);
      crit = zz::imo_criteria(ship, t);
      j["rudder_deg"] = delta;
      j["complete"] = t.complete;
      j["propeller_rps"] = t.rpm;
      j["advance_m"] = t.advance_m;
      j["advance_L"] = t.advance_m / ship.L;
      j["transfer_m"] = t.transfer_m;
      j["transfer_L"] = t.transfer_m / ship.L;
      j["tactical_diameter_m"] = t.tactical_diameter_m;
      j["tactical_diameter_L"] = t.tactical_diameter_m / ship.L;
      j["steady_diameter_m"] = t.steady_diameter_m;
      j["steady_turning_rate_deg_s"] = t.steady_turning_rate_deg_s;
      j["steady_speed_m_s"] = t.steady_speed;
      j["speed_loss"] = t.speed_loss;
      j["steady_drift_deg"] = t.steady_drift_deg;
      j["time_to_90_s"] = t.time_to_90_s;
      j["time_to_180_s"] = t.time_to_180_s;
      std::snprintf(
          b, sizeof b,
          "turning circle, rudder %+.1f deg, n = %.4f rps%s\n"
          "advance              %8.3f m  (%.3f L)\ntransfer             %8.3f m  (%.3f L)\n"
          "tactical diameter    %8.3f m  (%.3f L)\nsteady diameter      %8.3f m  (%.3f L)\n"
          "steady turning rate  %8.4f deg/s\nspeed loss           %8.1f %%\n"
          "steady drift angle   %8.2f deg\n",
          delta, t.rpm, t.complete ? "" : " (INCOMPLETE)", t.advance_m, t.advance_m / ship.L,
          t.transfer_m, t.transfer_m / ship.L, t.tactical_diameter_m,
          t.tactical_diameter_m / ship.L, t.steady_diameter_m, t.steady_diameter_m / ship.L,
          t.steady_turning_rate_deg_s, 100.0 * t.speed_loss, t.steady_drift_deg);
      human = b;
      history = t.history;
    } else {
      const double secs = spec.seconds > 0.0 ? spec.seconds : 100.0 * ship.L / ship.approach_speed;
      const zz::StraightResult r = zz::straight_run(ship, secs, so);
      j["duration_s"] = r.duration_s;
      j["propeller_rps"] = r.rpm;
      j["max_heading_drift_rad"] = r.max_heading_drift_rad;
      j["max_speed_change_m_s"] = r.max_speed_change;
      j["max_lateral_drift_m"] = r.max_lateral_drift_m;
      std::snprintf(b, sizeof b,
                    "straight run for %.2f s at n = %.4f rps\nmax heading drift  %.3g rad\n"
                    "max speed change   %.3g m/s\nmax lateral drift  %.3g m\n",
                    r.duration_s, r.rpm, r.max_heading_drift_rad, r.max_speed_change,
                    r.max_lateral_drift_m);
      human = b;
      history = r.history;
    }
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("--test ") + spec.text + ": " + e.what());
  }
  bool all_pass = true;
  j["imo"] = criteria_json(crit, all_pass);
  j["imo_pass"] = all_pass;
  std::vector<std::string> files;
  if (!o.out.empty()) write_outputs(o.out, ship, history, spec.text, files);
  j["files"] = files;

  if (o.json) {
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::printf("ship: %s (L = %.3f m, U0 = %.4f m/s, full-scale L/U = %.1f s)\n", ship.name.c_str(),
              ship.L, ship.approach_speed, zz::full_scale_l_over_u(ship));
  for (const std::string& n : ship.notes) std::printf("note: %s\n", n.c_str());
  std::fputs(human.c_str(), stdout);
  if (spec.kind != TestSpec::straight) print_criteria(crit);
  for (const std::string& f : files) std::printf("wrote %s\n", f.c_str());
}

}  // namespace

void add_zigzag_commands(CLI::App& app) {
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "zigzag", "Manoeuvring simulation (MMG): zigzag, turning circle or straight run");
  auto* ship = cmd->add_option("--ship", opts->ship,
                               "built-in ship (kvlcc2) or a TOML ship file (docs/zigzag.md)")
                   ->capture_default_str();
  auto* hull = cmd->add_option("--hull", opts->hull,
                               "IGES hull: derivatives by Kijima + stern term, propeller and "
                               "rudder scaled from KVLCC2 (with --draft and the hull options)");
  hull->excludes(ship);
  add_hull_options(*cmd, opts->hull_options);
  cmd->add_option("--test", opts->test,
                  "10/10, 20/20 or any δ/ψ zigzag; turn:ANGLE (e.g. turn:35); straight[:SECONDS]")
      ->capture_default_str();
  cmd->add_flag("--port-first", opts->port_first,
                "zigzag: rudder first to port (default starboard); turn: turn to port");
  cmd->add_flag("--json", opts->json, "print one JSON object with the results");
  cmd->add_option("-o,--out", opts->out, "folder for history.csv, heading_rudder.svg, track.svg");
  cmd->add_option("--save-ship", opts->save_ship,
                  "write the ship as simulated (e.g. derived from --hull) as a TOML ship file");
  cmd->add_option("--dt", opts->dt, "time step in seconds (default L/U0/100)");
  cmd->add_option("--wp0", opts->wp0, "wake fraction w_P0 from a self-propulsion result");
  cmd->add_option("--tp", opts->tp, "thrust deduction t_P from a self-propulsion result");
  cmd->add_flag("--symmetric", opts->symmetric,
                "turn the port/starboard asymmetry terms (C_2, γ_R) off");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace hullopt::app
