#include "hullopt/zigzag/toml_ship.hpp"

#include <toml++/toml.h>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "hullopt/zigzag/kijima.hpp"

namespace hullopt::zigzag {

namespace {

struct Key {
  const char* name;
  double* value;
  bool required;  // in a file without base or [form]
};

// The numeric keys of every section, bound to the fields of `s` (docs/zigzag.md lists them).
std::vector<std::pair<std::string, std::vector<Key>>> ship_keys(Ship& s) {
  HullDerivatives& h = s.hull;
  Propeller& p = s.propeller;
  Rudder& r = s.rudder;
  return {
      {"particulars",
       {{"rho", &s.rho, true},
        {"L", &s.L, true},
        {"B", &s.B, true},
        {"d", &s.d, true},
        {"volume", &s.volume, true},
        {"x_G", &s.x_G, true},
        {"k_zz", &s.k_zz, true},
        {"scale", &s.scale, false}}},
      {"added_mass", {{"m_x", &s.m_x, true}, {"m_y", &s.m_y, true}, {"J_z", &s.J_z, true}}},
      {"hull",
       {{"R0", &h.R0, true},        {"X_vv", &h.X_vv, false},     {"X_vr", &h.X_vr, false},
        {"X_rr", &h.X_rr, false},   {"X_vvvv", &h.X_vvvv, false}, {"Y_v", &h.Y_v, true},
        {"Y_R", &h.Y_R, true},      {"Y_vvv", &h.Y_vvv, false},   {"Y_vvr", &h.Y_vvr, false},
        {"Y_vrr", &h.Y_vrr, false}, {"Y_rrr", &h.Y_rrr, false},   {"N_v", &h.N_v, true},
        {"N_R", &h.N_R, true},      {"N_vvv", &h.N_vvv, false},   {"N_vvr", &h.N_vvr, false},
        {"N_vrr", &h.N_vrr, false}, {"N_rrr", &h.N_rrr, false},   {"Y_vav", &h.Y_vav, false},
        {"Y_rar", &h.Y_rar, false}, {"N_vav", &h.N_vav, false},   {"N_rar", &h.N_rar, false}}},
      {"propeller",
       {{"D", &p.diameter, true},
        {"x_P", &p.x_P, true},
        {"t_P", &p.t_P, true},
        {"w_P0", &p.w_P0, true},
        {"k0", &p.k0, true},
        {"k1", &p.k1, true},
        {"k2", &p.k2, true},
        {"C1", &p.C1, true},
        {"C2_pos", &p.C2_pos, true},
        {"C2_neg", &p.C2_neg, true}}},
      {"rudder",
       {{"A_R", &r.area, true},
        {"H_R", &r.height, true},
        {"aspect_ratio", &r.aspect_ratio, true},
        {"f_alpha", &r.f_alpha, false},
        {"t_R", &r.t_R, true},
        {"a_H", &r.a_H, true},
        {"x_H", &r.x_H, true},
        {"x_R", &r.x_R, true},
        {"epsilon", &r.epsilon, true},
        {"kappa", &r.kappa, true},
        {"l_R", &r.l_R, true},
        {"gamma_neg", &r.gamma_neg, true},
        {"gamma_pos", &r.gamma_pos, true},
        {"max_angle_deg", &r.max_angle_deg, false}}},
      {"condition",
       {{"U0", &s.approach_speed, true}, {"rudder_rate_deg_s", &s.rudder_rate_deg_s, true}}},
  };
}

std::vector<Key> form_keys(HullForm& f) {
  return {{"L", &f.L, true},
          {"B", &f.B, true},
          {"d", &f.d, true},
          {"Cb", &f.Cb, true},
          {"volume", &f.volume, false},
          {"Cm", &f.Cm, false},
          {"Cwp", &f.Cwp, false},
          {"cp_aft", &f.cp_aft, false},
          {"cwp_aft", &f.cwp_aft, false},
          {"lcb_from_fp", &f.lcb_from_fp, false}};
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node* at, const std::string& msg) const {
    std::string where = source_;
    if (at != nullptr && at->source().begin.line > 0) {
      where += ":" + std::to_string(at->source().begin.line);
    }
    throw ShipFileError(where + ": " + msg);
  }

  // Reads the keys of one table into their fields; returns the names set.
  std::set<std::string> read_table(const toml::table& t, const std::string& section,
                                   const std::vector<Key>& keys) const {
    std::set<std::string> seen;
    for (const auto& [k, node] : t) {
      const std::string name(k.str());
      const Key* key = nullptr;
      for (const Key& c : keys) {
        if (name == c.name) key = &c;
      }
      if (key == nullptr) fail(&node, "unknown key '" + section + "." + name + "'");
      if (!node.is_number()) {
        fail(&node, "key '" + section + "." + name + "' must be a number");
      }
      *key->value = node.value<double>().value();
      seen.insert(name);
    }
    return seen;
  }

  void require_all(const toml::table& root, const std::string& section,
                   const std::vector<Key>& keys, const std::set<std::string>& seen) const {
    for (const Key& k : keys) {
      if (k.required && !seen.contains(k.name)) {
        fail(&root, "missing key '" + section + "." + k.name +
                        "' (or start from a built-in ship with base = \"kvlcc2\")");
      }
    }
  }

 private:
  std::string source_;
};

}  // namespace

Ship builtin_ship(std::string_view name) {
  if (name == "kvlcc2" || name == "KVLCC2") return kvlcc2();
  throw ShipFileError("unknown ship '" + std::string(name) +
                      "': the built-in ships are: kvlcc2 (or give a .toml ship file)");
}

Ship parse_ship_toml(std::string_view text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw ShipFileError(source_name + ":" + std::to_string(e.source().begin.line) + ": " +
                        std::string(e.description()));
  }
  const Reader rd(source_name);
  static const std::set<std::string> sections = {"particulars", "added_mass", "hull", "propeller",
                                                 "rudder",      "condition",  "form"};
  std::string name;
  std::string base;
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "name" || key == "base") {
      if (!node.is_string()) rd.fail(&node, "key '" + key + "' must be a string");
      (key == "name" ? name : base) = *node.value<std::string>();
    } else if (sections.contains(key)) {
      if (!node.is_table()) rd.fail(&node, "'" + key + "' must be a table ([" + key + "])");
    } else {
      rd.fail(&node, "unknown key '" + key + "'");
    }
  }

  Ship ship;
  bool complete_start = false;
  if (!base.empty()) {
    try {
      ship = builtin_ship(base);
    } catch (const ShipFileError& e) {
      rd.fail(root.get("base"), std::string("base: ") + e.what());
    }
    complete_start = true;
  }
  if (const toml::table* ft = root["form"].as_table()) {
    HullForm form;
    const std::vector<Key> fk = form_keys(form);
    const auto seen = rd.read_table(*ft, "form", fk);
    rd.require_all(*ft, "form", fk, seen);
    const Ship reference = base.empty() ? kvlcc2() : ship;
    try {
      ship = ship_from_hull_form(form, reference, name.empty() ? source_name : name);
    } catch (const std::invalid_argument& e) {
      rd.fail(ft, e.what());
    }
    complete_start = true;
  }
  if (!name.empty()) ship.name = name;
  if (ship.name.empty()) ship.name = source_name;

  const auto keys = ship_keys(ship);
  for (const auto& [section, list] : keys) {
    const toml::table* t = root[section].as_table();
    std::set<std::string> seen;
    if (t != nullptr) seen = rd.read_table(*t, section, list);
    if (!complete_start) rd.require_all(t != nullptr ? *t : root, section, list, seen);
  }
  try {
    validate(ship);
  } catch (const std::invalid_argument& e) {
    rd.fail(nullptr, e.what());
  }
  return ship;
}

Ship read_ship_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ShipFileError(file.string() + ": cannot open the ship file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_ship_toml(ss.str(), file.string());
}

std::string to_toml(const Ship& ship) {
  Ship copy = ship;
  std::ostringstream out;
  std::string escaped;
  for (char c : ship.name) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  out << "# hullopt ship file (docs/zigzag.md). Non-dimensional values as in the MMG standard\n"
         "# method (Yasukawa & Yoshimura 2015); lengths in m, positions marked /L in the docs.\n";
  for (const std::string& n : ship.notes) out << "# note: " << n << "\n";
  out << "name = \"" << escaped << "\"\n";
  for (const auto& [section, list] : ship_keys(copy)) {
    out << "\n[" << section << "]\n";
    for (const Key& k : list) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", *k.value);
      out << k.name << " = " << buf << "\n";
    }
  }
  return out.str();
}

}  // namespace hullopt::zigzag
