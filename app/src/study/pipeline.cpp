#include "hullopt/study/pipeline.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/blend.hpp"
#include "hullopt/zigzag/kijima.hpp"
#include "hullopt/zigzag/toml_ship.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json quantities_json(const Quantities& q) {
  json j = json::object();
  for (const auto& [k, v] : q) j[k] = v;
  return j;
}

bool needs(const std::vector<Stage>& stages, Stage s) {
  for (Stage t : stages)
    if (t == s) return true;
  return false;
}

}  // namespace

DesignPoint design_from_vector(const StudyConfig& c, std::span<const double> x) {
  DesignPoint d{c.design.t.lower, c.design.dcp.lower, c.design.dlp.lower};
  std::size_t i = 0;
  for (auto [v, out] :
       {std::pair{&c.design.t, &d.t}, {&c.design.dcp, &d.dcp}, {&c.design.dlp, &d.dlp}}) {
    if (!v->free()) continue;
    if (i >= x.size()) throw std::invalid_argument("design vector too short");
    *out = x[i++];
  }
  if (i != x.size()) throw std::invalid_argument("design vector too long");
  return d;
}

std::vector<double> vector_from_design(const StudyConfig& c, const DesignPoint& d) {
  std::vector<double> x;
  if (c.design.t.free()) x.push_back(d.t);
  if (c.design.dcp.free()) x.push_back(d.dcp);
  if (c.design.dlp.free()) x.push_back(d.dlp);
  return x;
}

Parents load_parents(const StudyConfig& c) {
  Parents p;
  p.reference = c.reference_parent;
  for (const auto& s : c.parents) {
    app::HullOptions o;
    o.unit = s.unit;
    o.axes = s.axes;
    o.body = s.body;
    o.draft = s.draft;
    o.waterline = s.waterline;
    o.lpp = s.lpp;
    o.ap = s.ap;
    try {
      app::LoadedHull h = app::load_hull(s.file, o);
      h.hull.name = s.name;
      p.hydrostatics.push_back(nurbs::hydrostatics(h.hull));
      p.hulls.push_back(std::move(h.hull));
      p.names.push_back(s.name);
    } catch (const app::UserError& e) {
      throw StudyError(c.file.string() + ": parent '" + s.name + "': " + e.what());
    }
  }
  if (p.hulls.size() == 2) {
    try {
      nurbs::check_same_layout(p.hulls[0], p.hulls[1]);
    } catch (const nurbs::BlendError& e) {
      throw StudyError(c.file.string() + ": parents '" + p.names[0] + "' and '" + p.names[1] +
                       "' cannot be blended: " + e.what());
    }
  }
  return p;
}

std::vector<DesignPoint> parent_designs(const StudyConfig& c) {
  if (c.parents.size() == 1) return {DesignPoint{c.design.t.lower, 0.0, 0.0}};
  return {DesignPoint{0.0, 0.0, 0.0}, DesignPoint{1.0, 0.0, 0.0}};
}

std::vector<Stage> needed_stages(const StudyConfig& c) {
  std::vector<Stage> s{Stage::hydrostatics};
  auto add = [&](Stage t) {
    if (!needs(s, t)) s.push_back(t);
  };
  std::vector<std::string> names = c.objectives;
  for (const auto& k : c.constraints) names.push_back(k.quantity);
  bool zig = false, sp = false, tow = false;
  for (const auto& n : names) {
    const QuantityInfo* q = find_quantity(n);
    if (q == nullptr) continue;
    zig = zig || q->stage == Stage::zigzag;
    sp = sp || q->stage == Stage::selfprop;
    tow = tow || q->stage == Stage::towed;
  }
  if (c.manoeuvring.wake == "selfprop" && zig) sp = true;
  if (sp) tow = true;  // self-propulsion starts from the towed solution (and needs SFC's 1 + k)
  if (tow) add(Stage::towed);
  if (sp) add(Stage::selfprop);
  if (zig) add(Stage::zigzag);
  return s;
}

std::optional<std::string> stage_unavailable(const std::string& stage) {
  if (stage == "grid" || stage == "towed")
    return "stage " + stage +
           " not available in this build (needs the grid generator, issue 4, and the RANS "
           "solver, issue 5)";
  if (stage == "selfprop")
    return std::string(
        "stage selfprop not available in this build (needs the self-propulsion module, issue 6)");
  return std::nullopt;
}

// ---- stages --------------------------------------------------------------------------------

nurbs::HullSurface modify_stage(const Parents& parents, const DesignSpace& space,
                                const DesignPoint& d) {
  nurbs::HullSurface hull;
  try {
    hull = parents.hulls.size() == 2
               ? nurbs::blend(parents.hulls[0], parents.hulls[1], d.t, space.allow_extrapolation)
               : parents.hulls[0];
  } catch (const nurbs::BlendError& e) {
    throw StageFailure("modify", std::string("blending: ") + e.what());
  }
  const double dcp = d.dcp * space.dcp_max, dlp = d.dlp * space.dlp_max;
  if (dcp != 0.0 || dlp != 0.0)
    throw StageFailure("modify",
                       "Cp-curve control (ΔCp, ΔLp; Eq. 12) not available in this build: the nurbs "
                       "module has no section shifting yet (issue 3); fix dCp = 0 and dLp = 0 in "
                       "[design] to run blending only");
  hull.name = "design";
  return hull;
}

Quantities hydrostatic_quantities(const nurbs::Hydrostatics& h, const nurbs::Hydrostatics& ref) {
  return {{"displacement", h.volume},
          {"displacement_ratio", h.volume / ref.volume},
          {"wetted_surface", h.wetted_surface},
          {"wetted_surface_ratio", h.wetted_surface / ref.wetted_surface},
          {"cb", h.cb},
          {"cp", h.cp},
          {"cp_aft", h.cp_aft},
          {"cp_fwd", h.cp_fwd},
          {"cm", h.cm},
          {"cwp", h.cwp},
          {"lcb", h.lcb / h.lpp}};
}

TowedResult towed_stage(const StudyConfig&, const nurbs::HullSurface&, const nurbs::Hydrostatics&,
                        const fs::path&) {
  throw StageFailure("grid", stage_unavailable("grid")->substr(11));
}

SelfPropResult selfprop_stage(const StudyConfig&, const nurbs::HullSurface&,
                              const nurbs::Hydrostatics&, const TowedResult&, const fs::path&) {
  throw StageFailure("selfprop", stage_unavailable("selfprop")->substr(15));
}

ZigzagOutput zigzag_stage(const StudyConfig& c, const nurbs::Hydrostatics& h,
                          const SelfPropResult* sp) {
  namespace zz = hullopt::zigzag;
  const auto& m = c.manoeuvring;
  zz::Ship reference;
  try {
    const fs::path p(m.reference_ship);
    if (p.has_extension() || m.reference_ship.find('/') != std::string::npos)
      reference = zz::read_ship_file(p.is_absolute() ? p : c.file.parent_path() / p);
    else
      reference = zz::builtin_ship(m.reference_ship);
  } catch (const std::exception& e) {
    throw StageFailure("zigzag", std::string("manoeuvring.reference_ship: ") + e.what());
  }
  ZigzagOutput out;
  try {
    zz::Ship ship =
        zz::ship_from_hull_form(zz::hull_form_from_hydrostatics(h), reference, "design");
    const bool use_sp = m.wake == "selfprop" || (m.wake == "auto" && sp != nullptr);
    if (use_sp) {
      if (sp == nullptr)
        throw StageFailure("zigzag",
                           "manoeuvring.wake = \"selfprop\" needs the self-propulsion stage");
      const double wt = sp->q.at("1-wT"), t = sp->q.at("1-t");
      ship = zz::with_self_propulsion(ship, 1.0 - wt, 1.0 - t, "study self-propulsion");
    }
    out.notes = ship.notes;
    const auto slash = m.test.find('/');
    const double delta = std::stod(m.test.substr(0, slash)),
                 psi = std::stod(m.test.substr(slash + 1));
    zz::SimOptions so;
    so.record = true;
    so.record_every = ship.L / ship.approach_speed / 20.0;
    out.result = zz::zigzag(ship, delta, psi, m.first_side, so);
  } catch (const StageFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw StageFailure("zigzag", e.what());
  }
  if (!out.result.complete)
    throw StageFailure("zigzag",
                       "the " + m.test + " zigzag did not complete (no second overshoot)");
  out.q["OSA"] = out.result.first_overshoot_deg;
  out.q["OSA2"] = out.result.second_overshoot_deg;
  return out;
}

double constraint_value(const ConstraintSpec& k, double q) {
  auto scaled = [](double diff, double bound) {
    return bound != 0.0 ? diff / std::abs(bound) : diff;
  };
  double g = -HUGE_VAL;
  if (k.min) g = std::max(g, scaled(*k.min - q, *k.min));
  if (k.max) g = std::max(g, scaled(q - *k.max, *k.max));
  return g;
}

json EvaluationResult::to_json() const {
  json j{{"status", status},
         {"computed", quantities_json(computed)},
         {"corrected", quantities_json(corrected)},
         {"objectives", objectives},
         {"constraints", constraints},
         {"stage_seconds", stage_seconds}};
  if (!failed_stage.empty()) j["failed_stage"] = failed_stage;
  if (!reason.empty()) j["reason"] = reason;
  return j;
}

void write_file_atomic(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    o << text;
    o.flush();
    if (!o) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

void write_hull_iges(const nurbs::HullSurface& hull, const fs::path& file) {
  iges::WriteOptions w;
  w.unit = iges::Unit::metre;
  w.description =
      "hullopt ship-frame lpp=" + std::to_string(hull.lpp) + " draft=" + std::to_string(hull.draft);
  iges::write_iges(file, hull.patches, w);
}

// ---- the pipeline --------------------------------------------------------------------------

Pipeline::Pipeline(StudyConfig c, Parents p)
    : c_(std::move(c)), p_(std::move(p)), corr_(c_.correlations), stages_(needed_stages(c_)) {}

EvaluationResult Pipeline::evaluate(const DesignPoint& d, const fs::path& folder,
                                    const std::atomic<bool>* cancel) const {
  EvaluationResult r;
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder);
  std::ostringstream log;
  const auto t_all = std::chrono::steady_clock::now();
  log << "design T = " << d.t << ", dCp = " << d.dcp << ", dLp = " << d.dlp << "\n";
  auto check_cancel = [&] {
    if (cancel != nullptr && cancel->load()) throw StageFailure("cancel", "cancelled (timeout)");
  };
  auto timed = [&](const std::string& name, auto&& fn) {
    check_cancel();
    const auto t0 = std::chrono::steady_clock::now();
    log << "stage " << name << " ...\n";
    fn();
    r.stage_seconds[name] = seconds_since(t0);
    log << "stage " << name << " done in " << r.stage_seconds[name] << " s\n";
  };
  auto finish = [&] {
    r.stage_seconds["total"] = seconds_since(t_all);
    log << "status " << r.status << (r.reason.empty() ? "" : ": " + r.reason) << "\n";
    try {
      write_file_atomic(folder / "log.txt", log.str());
      write_file_atomic(folder / "result.json", r.to_json().dump(2));
    } catch (const std::exception&) {
      // The database row is the record; a missing artifact only costs the report a picture.
    }
  };
  try {
    nurbs::HullSurface hull;
    nurbs::Hydrostatics h;
    timed("modify", [&] { hull = modify_stage(p_, c_.design, d); });
    try {
      write_hull_iges(hull, folder / "hull.igs");
    } catch (const std::exception& e) {
      log << "warning: hull.igs not written: " << e.what() << "\n";
    }
    timed("hydrostatics", [&] {
      try {
        h = nurbs::hydrostatics(hull);
      } catch (const std::exception& e) {
        throw StageFailure("hydrostatics", e.what());
      }
      if (!(h.volume > 0.0) || !std::isfinite(h.volume))
        throw StageFailure("hydrostatics", "the modified hull has no underwater volume");
      const Quantities q = hydrostatic_quantities(h, p_.reference_hydrostatics());
      r.computed.insert(q.begin(), q.end());
      write_file_atomic(folder / "hydrostatics.json", app::hydrostatics_json(h).dump(2));
    });
    // Geometric gate: a design that breaks a bound on a hydrostatic quantity stops here.
    if (c_.optimizer.gate_infeasible) {
      const Quantities q = corr_.apply(r.computed);
      std::string why;
      for (const auto& k : c_.constraints) {
        if (find_quantity(k.quantity)->stage != Stage::hydrostatics) continue;
        const double v = q.at(k.quantity);
        if (constraint_value(k, v) > 0.0) {
          std::ostringstream s;
          s << k.quantity << " = " << v << (k.min && v < *k.min ? " < min " : " > max ")
            << (k.min && v < *k.min ? *k.min : *k.max);
          why += (why.empty() ? "" : "; ") + s.str();
        }
      }
      if (!why.empty()) {
        r.status = "infeasible";
        r.failed_stage = "constraints";
        r.reason = "infeasible at the geometric gate: " + why;
        r.corrected = q;
        for (const auto& k : c_.constraints)
          if (q.contains(k.quantity))
            r.constraints.push_back(constraint_value(k, q.at(k.quantity)));
        finish();
        return r;
      }
    }
    std::optional<TowedResult> towed;
    std::optional<SelfPropResult> sp;
    if (needs(stages_, Stage::towed)) {
      timed("towed", [&] {
        towed = towed_stage(c_, hull, h, folder);
        r.computed.insert(towed->q.begin(), towed->q.end());
        write_file_atomic(folder / "forces.json", towed->report.dump(2));
      });
    }
    if (needs(stages_, Stage::selfprop)) {
      timed("selfprop", [&] {
        sp = selfprop_stage(c_, hull, h, *towed, folder);
        r.computed.insert(sp->q.begin(), sp->q.end());
        write_file_atomic(folder / "selfprop.json", sp->report.dump(2));
      });
    }
    if (needs(stages_, Stage::zigzag)) {
      timed("zigzag", [&] {
        const ZigzagOutput z = zigzag_stage(c_, h, sp ? &*sp : nullptr);
        r.computed.insert(z.q.begin(), z.q.end());
        json j{{"test", c_.manoeuvring.test},
               {"first_overshoot_deg", z.result.first_overshoot_deg},
               {"second_overshoot_deg", z.result.second_overshoot_deg},
               {"period_s", z.result.period_s},
               {"rpm", z.result.rpm},
               {"notes", z.notes}};
        write_file_atomic(folder / "zigzag.json", j.dump(2));
        std::ostringstream csv;
        csv << "t_s,psi_deg,delta_deg\n";
        constexpr double deg = 180.0 / 3.14159265358979323846;
        for (const auto& s : z.result.history)
          csv << s.t << ',' << s.s.psi * deg << ',' << s.delta * deg << '\n';
        write_file_atomic(folder / "zigzag.csv", csv.str());
      });
    }
    timed("objectives", [&] {
      r.corrected = corr_.apply(r.computed);
      for (const auto& o : c_.objectives) r.objectives.push_back(r.corrected.at(o));
      for (const auto& k : c_.constraints)
        r.constraints.push_back(constraint_value(k, r.corrected.at(k.quantity)));
    });
  } catch (const StageFailure& e) {
    r.status = "failed";
    r.failed_stage = e.stage;
    r.reason = e.what();
  } catch (const std::exception& e) {
    r.status = "failed";
    r.failed_stage = "unknown";
    r.reason = e.what();
  }
  finish();
  return r;
}

}  // namespace hullopt::study
