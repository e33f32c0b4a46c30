// The study database: one SQLite file per study holding the problem definition, every evaluation
// (committed the moment it finishes), each generation's population and generator state, and the
// code version. Schema in docs/optimizer.md.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hullopt/optimizer/evaluation.hpp"

struct sqlite3;

namespace hullopt::opt {

struct StoredEvaluation {
  long id = 0;
  int generation = 0;  // the generation (or SQP iteration batch) that asked for it
  Evaluation e;
};

struct GenerationRecord {
  int generation = 0;
  std::string population;  // JSON array of {"x":[...],"f":[...],"cv":v,"failed":b}
  std::string rng_state;
  long evaluations = 0;  // designs requested up to and including this generation
};

// Exact text key of a design vector (the bit patterns in hex): identical vectors, identical keys.
std::string design_key(const Vec& x);
// Vectors as JSON arrays with 17 significant digits (exact round trip).
std::string vec_to_json(const Vec& v);
Vec vec_from_json(const std::string& s);  // throws std::invalid_argument on bad text

class StudyDb {
 public:
  // Opens or creates the file. Throws std::runtime_error naming the file when it cannot be opened
  // or is not a hullopt study database.
  explicit StudyDb(const std::string& path);
  ~StudyDb();
  StudyDb(const StudyDb&) = delete;
  StudyDb& operator=(const StudyDb&) = delete;

  const std::string& path() const { return path_; }

  void set_meta(const std::string& key, const std::string& value);
  std::optional<std::string> meta(const std::string& key) const;

  // Inserts, or replaces the row of the same design vector; one transaction, durable on return.
  void put_evaluation(const Evaluation& e, int generation, const std::string& artifact = {});
  std::vector<StoredEvaluation> evaluations() const;
  long count_evaluations() const;

  void put_generation(const GenerationRecord& g);
  std::optional<GenerationRecord> generation(int gen) const;
  std::vector<GenerationRecord> generations() const;

 private:
  void exec(const std::string& sql) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace hullopt::opt
