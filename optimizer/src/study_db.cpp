#include "hullopt/optimizer/study_db.hpp"

#include <sqlite3.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace hullopt::opt {
namespace {

constexpr int kSchemaVersion = 1;

const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS evaluations(
  id INTEGER PRIMARY KEY,
  xkey TEXT NOT NULL UNIQUE,
  x TEXT NOT NULL,
  f TEXT, g TEXT, h TEXT,
  status TEXT NOT NULL,
  error TEXT NOT NULL DEFAULT '',
  wall_s REAL, worker INTEGER, started REAL, finished REAL,
  attempts INTEGER NOT NULL DEFAULT 1,
  generation INTEGER NOT NULL DEFAULT 0,
  artifact TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS generations(
  generation INTEGER PRIMARY KEY,
  population TEXT NOT NULL,
  rng_state TEXT NOT NULL,
  evaluations INTEGER NOT NULL);
)sql";

// A prepared statement that finalizes itself.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::string& path) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& real(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& integer(int i, long v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& null(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  std::string col_text(int i) const {
    const auto* p = sqlite3_column_text(s_, i);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
  }
  bool col_null(int i) const { return sqlite3_column_type(s_, i) == SQLITE_NULL; }
  double col_real(int i) const { return sqlite3_column_double(s_, i); }
  long col_int(int i) const { return static_cast<long>(sqlite3_column_int64(s_, i)); }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw std::runtime_error("study database '" + path_ + "': " + what + ": " +
                             sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

std::string design_key(const Vec& x) {
  std::string k;
  char buf[17];
  for (double v : x) {
    if (v == 0.0) v = 0.0;  // -0 and +0 are the same design
    std::snprintf(buf, sizeof buf, "%016llx",
                  static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(v)));
    if (!k.empty()) k += ':';
    k += buf;
  }
  return k;
}

std::string vec_to_json(const Vec& v) {
  std::string s = "[";
  char buf[32];
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]))
      std::snprintf(buf, sizeof buf, "%.17g", v[i]);
    else
      std::snprintf(buf, sizeof buf, "null");
    if (i) s += ',';
    s += buf;
  }
  return s + "]";
}

Vec vec_from_json(const std::string& s) {
  Vec v;
  const char* p = s.c_str();
  auto bad = [&]() { throw std::invalid_argument("not a JSON array of numbers: '" + s + "'"); };
  while (*p == ' ') ++p;
  if (*p++ != '[') bad();
  while (*p == ' ') ++p;
  if (*p == ']') return v;
  for (;;) {
    while (*p == ' ') ++p;
    if (std::string_view(p).starts_with("null")) {
      v.push_back(std::nan(""));
      p += 4;
    } else {
      char* end = nullptr;
      const double d = std::strtod(p, &end);
      if (end == p) bad();
      v.push_back(d);
      p = end;
    }
    while (*p == ' ') ++p;
    if (*p == ']') return v;
    if (*p++ != ',') bad();
  }
}

StudyDb::StudyDb(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open study database '" + path + "': " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // WAL with full sync: each finished evaluation survives a kill -9 or a power loss.
    exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
    exec(kSchema);
    const auto v = meta("schema_version");
    if (!v) {
      set_meta("schema_version", std::to_string(kSchemaVersion));
    } else if (*v != std::to_string(kSchemaVersion)) {
      throw std::runtime_error("study database '" + path + "' has schema version " + *v +
                               ", this hullopt reads version " + std::to_string(kSchemaVersion));
    }
  } catch (const std::runtime_error& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    const std::string what = e.what();
    if (what.find("file is not a database") != std::string::npos)
      throw std::runtime_error("'" + path + "' is not a hullopt study database (not SQLite)");
    throw;
  }
}

StudyDb::~StudyDb() {
  sqlite3_close(db_);
}

void StudyDb::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    throw std::runtime_error("study database '" + path_ + "': " + msg);
  }
}

void StudyDb::set_meta(const std::string& key, const std::string& value) {
  Stmt s(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)", path_);
  s.text(1, key).text(2, value).step();
}

std::optional<std::string> StudyDb::meta(const std::string& key) const {
  Stmt s(db_, "SELECT value FROM meta WHERE key = ?", path_);
  s.text(1, key);
  if (!s.step()) return std::nullopt;
  return s.col_text(0);
}

void StudyDb::put_evaluation(const Evaluation& e, int generation, const std::string& artifact) {
  Stmt s(db_,
         "INSERT INTO evaluations(xkey, x, f, g, h, status, error, wall_s, worker, started, "
         "finished, attempts, generation, artifact) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?) "
         "ON CONFLICT(xkey) DO UPDATE SET f=excluded.f, g=excluded.g, h=excluded.h, "
         "status=excluded.status, error=excluded.error, wall_s=excluded.wall_s, "
         "worker=excluded.worker, started=excluded.started, finished=excluded.finished, "
         "attempts=excluded.attempts, artifact=excluded.artifact",
         path_);
  s.text(1, design_key(e.x)).text(2, vec_to_json(e.x));
  if (e.ok()) {
    s.text(3, vec_to_json(e.out.f)).text(4, vec_to_json(e.out.g)).text(5, vec_to_json(e.out.h));
  } else {
    s.null(3).null(4).null(5);
  }
  s.text(6, std::string(to_string(e.status))).text(7, e.error).real(8, e.wall_s);
  s.integer(9, e.worker).real(10, e.started).real(11, e.finished).integer(12, e.attempts);
  s.integer(13, generation).text(14, artifact.empty() ? e.out.artifact : artifact);
  s.step();
}

std::vector<StoredEvaluation> StudyDb::evaluations() const {
  Stmt s(db_,
         "SELECT id, x, f, g, h, status, error, wall_s, worker, started, finished, attempts, "
         "generation, artifact FROM evaluations ORDER BY id",
         path_);
  std::vector<StoredEvaluation> out;
  while (s.step()) {
    StoredEvaluation r;
    r.id = s.col_int(0);
    r.e.x = vec_from_json(s.col_text(1));
    if (!s.col_null(2)) {
      r.e.out.f = vec_from_json(s.col_text(2));
      r.e.out.g = vec_from_json(s.col_text(3));
      r.e.out.h = vec_from_json(s.col_text(4));
    }
    r.e.status = eval_status_from_string(s.col_text(5));
    r.e.error = s.col_text(6);
    r.e.wall_s = s.col_real(7);
    r.e.worker = static_cast<int>(s.col_int(8));
    r.e.started = s.col_real(9);
    r.e.finished = s.col_real(10);
    r.e.attempts = static_cast<int>(s.col_int(11));
    r.generation = static_cast<int>(s.col_int(12));
    r.e.out.artifact = s.col_text(13);
    out.push_back(std::move(r));
  }
  return out;
}

long StudyDb::count_evaluations() const {
  Stmt s(db_, "SELECT COUNT(*) FROM evaluations", path_);
  s.step();
  return s.col_int(0);
}

void StudyDb::put_generation(const GenerationRecord& g) {
  Stmt s(db_,
         "INSERT OR REPLACE INTO generations(generation, population, rng_state, evaluations) "
         "VALUES(?,?,?,?)",
         path_);
  s.integer(1, g.generation).text(2, g.population).text(3, g.rng_state).integer(4, g.evaluations);
  s.step();
}

std::optional<GenerationRecord> StudyDb::generation(int gen) const {
  Stmt s(db_,
         "SELECT generation, population, rng_state, evaluations FROM generations WHERE "
         "generation = ?",
         path_);
  s.integer(1, gen);
  if (!s.step()) return std::nullopt;
  return GenerationRecord{static_cast<int>(s.col_int(0)), s.col_text(1), s.col_text(2),
                          s.col_int(3)};
}

std::vector<GenerationRecord> StudyDb::generations() const {
  Stmt s(db_,
         "SELECT generation, population, rng_state, evaluations FROM generations ORDER BY "
         "generation",
         path_);
  std::vector<GenerationRecord> out;
  while (s.step())
    out.push_back({static_cast<int>(s.col_int(0)), s.col_text(1), s.col_text(2), s.col_int(3)});
  return out;
}

}  // namespace hullopt::opt
