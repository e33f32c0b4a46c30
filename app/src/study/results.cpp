// Reading a study's results back from OUT, the decision-maker's pick, and IGES export.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hullopt/optimizer/pareto.hpp"
#include "hullopt/optimizer/study_db.hpp"
#include "hullopt/study/study.hpp"

namespace hullopt::study {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

json read_json(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;
  }
}

}  // namespace

bool DesignRecord::feasible() const {
  if (status != "ok") return false;
  for (double g : constraints)
    if (g > 0.0) return false;
  return true;
}

StudyResults read_results(const fs::path& out) {
  const fs::path db_path = out / "study.sqlite";
  if (!fs::exists(db_path))
    throw StudyError(out.string() +
                     ": no study here (no study.sqlite); run `hullopt study run STUDY.toml` first");
  opt::StudyDb db(db_path.string());
  const auto toml_text = db.meta("study_toml");
  const auto file = db.meta("study_file");
  if (!toml_text || !file)
    throw StudyError(db_path.string() + ": not a `hullopt study` database (no study file stored)");
  StudyResults r;
  r.out = fs::absolute(out);
  r.config = parse_study(*toml_text, *file);
  for (const char* k : {"created", "code_version", "status", "variables"})
    if (auto v = db.meta(k)) r.meta[k] = *v;

  std::map<std::string, const opt::StoredEvaluation*> by_key;
  const auto evs = db.evaluations();
  for (const auto& e : evs) by_key[opt::design_key(e.e.x)] = &e;
  std::vector<std::vector<double>> parent_x;
  if (r.config.optimizer.evaluate_parents)
    for (const auto& d : parent_designs(r.config))
      parent_x.push_back(vector_from_design(r.config, d));

  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(r.out / "designs", ec)) {
    const json dj = read_json(entry.path() / "design.json");
    if (dj.is_null()) continue;
    DesignRecord d;
    d.number = dj.at("number").get<int>();
    d.x = dj.at("x").get<std::vector<double>>();
    d.point = {dj.at("T").get<double>(), dj.at("dCp").get<double>(), dj.at("dLp").get<double>()};
    d.result = read_json(entry.path() / "result.json");
    const auto it = by_key.find(opt::design_key(d.x));
    if (it == by_key.end()) {
      d.status = "unfinished";  // running when the study stopped; computed again on resume
    } else if (!d.result.is_null()) {
      d.status = d.result.at("status").get<std::string>();
      d.reason = d.result.value("reason", std::string());
      d.objectives = d.result.at("objectives").get<std::vector<double>>();
      d.constraints = d.result.at("constraints").get<std::vector<double>>();
    } else {
      d.status = it->second->e.ok() ? "ok" : "failed";
      d.reason = it->second->e.error;
      d.objectives = it->second->e.out.f;
      d.constraints = it->second->e.out.g;
    }
    for (std::size_t i = 0; i < parent_x.size(); ++i)
      if (parent_x[i] == d.x) {
        d.parent = true;
        d.label = r.config.parents[i].name;
      }
    if (d.label.empty()) d.label = design_folder_name(d.number);
    r.designs.push_back(std::move(d));
  }
  std::sort(r.designs.begin(), r.designs.end(),
            [](const auto& a, const auto& b) { return a.number < b.number; });
  std::vector<opt::Vec> f;
  std::vector<int> num;
  for (const auto& d : r.designs)
    if (d.feasible() && d.objectives.size() == r.config.objectives.size()) {
      f.push_back(d.objectives);
      num.push_back(d.number);
    }
  for (std::size_t i : opt::non_dominated(f)) r.pareto.push_back(num[i]);
  std::sort(r.pareto.begin(), r.pareto.end());
  return r;
}

int pick_design(const StudyResults& r, const std::vector<double>& weights) {
  if (r.pareto.empty())
    throw StudyError(r.out.string() + ": no feasible design yet, nothing to pick");
  std::vector<opt::Vec> front;
  for (int n : r.pareto)
    for (const auto& d : r.designs)
      if (d.number == n) front.push_back(d.objectives);
  if (!weights.empty()) {
    if (weights.size() != r.config.objectives.size())
      throw StudyError(fmt::format("--weights has {} values, the study has {} objectives",
                                   weights.size(), r.config.objectives.size()));
    for (double w : weights)
      if (!(w >= 0.0) || !std::isfinite(w))
        throw StudyError("--weights must be non-negative numbers");
    return r.pareto[opt::pick_weighted(front, weights)];
  }
  return r.pareto[opt::pick_nearest_utopia(front)];
}

void export_design(const StudyResults& r, int number, const fs::path& file) {
  const DesignRecord* d = nullptr;
  for (const auto& e : r.designs)
    if (e.number == number) d = &e;
  if (d == nullptr)
    throw StudyError(fmt::format("{}: no design {} (designs are 1..{})", r.out.string(), number,
                                 r.designs.empty() ? 0 : r.designs.back().number));
  // Rebuilt from the parents with the study's own modification, so the file is the design
  // exactly, whatever happened to the design folder.
  const Parents parents = load_parents(r.config);
  nurbs::HullSurface hull;
  try {
    hull = modify_stage(parents, r.config.design, d->point);
  } catch (const StageFailure& e) {
    throw StudyError(fmt::format("design {}: {}", number, e.what()));
  }
  hull.name = r.config.name + "-" + design_folder_name(number);
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  write_hull_iges(hull, file);
}

}  // namespace hullopt::study
