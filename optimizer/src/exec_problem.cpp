#include "hullopt/optimizer/exec_problem.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace hullopt::opt {
namespace fs = std::filesystem;

std::string format_design(const Vec& x, std::size_t n_obj, std::size_t n_ineq, std::size_t n_eq) {
  std::string s = "hullopt-design 1\n" + std::to_string(x.size()) + " " + std::to_string(n_obj) +
                  " " + std::to_string(n_ineq) + " " + std::to_string(n_eq) + "\n";
  char buf[32];
  for (double v : x) {
    std::snprintf(buf, sizeof buf, "%.17g\n", v);
    s += buf;
  }
  return s;
}

Outcome parse_result(const std::string& text, std::size_t n_obj, std::size_t n_ineq,
                     std::size_t n_eq) {
  Outcome o;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag[0] == '#') continue;
    if (tag == "fail") {
      std::string reason;
      std::getline(ls, reason);
      const auto b = reason.find_first_not_of(" \t");
      throw std::runtime_error(
          "program reported failure: " +
          (b == std::string::npos ? std::string("(no reason given)") : reason.substr(b)));
    }
    std::string value;
    if (!(ls >> value))
      throw std::runtime_error("result line " + std::to_string(lineno) + ": '" + tag +
                               "' without a value");
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0')
      throw std::runtime_error("result line " + std::to_string(lineno) + ": '" + value +
                               "' is not a number");
    if (tag == "f")
      o.f.push_back(v);
    else if (tag == "g")
      o.g.push_back(v);
    else if (tag == "h")
      o.h.push_back(v);
    else
      throw std::runtime_error("result line " + std::to_string(lineno) + ": unknown tag '" + tag +
                               "' (f, g, h or fail)");
  }
  auto count = [](const char* what, std::size_t got, std::size_t want) {
    if (got != want)
      throw std::runtime_error("result has " + std::to_string(got) + " " + what + " lines, the " +
                               "problem has " + std::to_string(want));
  };
  count("f", o.f.size(), n_obj);
  count("g", o.g.size(), n_ineq);
  count("h", o.h.size(), n_eq);
  return o;
}

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tail_of(const fs::path& log) {
  std::string s = read_file(log);
  if (s.size() > 400) s = "..." + s.substr(s.size() - 400);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Runs the program in dir; returns its exit status, or throws when cancelled (and kills it).
int run_program(const ExecSpec& spec, const fs::path& dir, const EvalContext& ctx) {
  std::vector<std::string> argv_s = {spec.program};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  argv_s.push_back("design.in");
  argv_s.push_back("result.out");
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  posix_spawn_file_actions_addopen(&fa, 1, "log.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  // Its own process group, so that a timeout kills the program and whatever it started.
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&at, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, spec.program.c_str(), &fa, &at, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  if (rc != 0)
    throw std::runtime_error("cannot start '" + spec.program + "': " + std::strerror(rc));
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0) throw std::runtime_error("waitpid failed for '" + spec.program + "'");
    if (ctx.cancelled()) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      throw std::runtime_error("'" + spec.program + "' killed (cancelled or timed out)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status;
}

}  // namespace

Problem make_exec_problem(const ExecSpec& spec) {
  if (spec.program.empty()) throw std::invalid_argument("exec problem: no program given");
  Problem p;
  p.name = "exec:" + spec.program;
  ExecSpec run_spec = spec;
  // The program runs inside its run folder, so a relative path must be made absolute now.
  if (spec.program.find('/') != std::string::npos && fs::path(spec.program).is_relative())
    run_spec.program = fs::absolute(spec.program).lexically_normal().string();
  run_spec.workdir = fs::absolute(spec.workdir).string();
  p.lower = spec.lower;
  p.upper = spec.upper;
  p.n_obj = spec.n_obj;
  p.n_ineq = spec.n_ineq;
  p.n_eq = spec.n_eq;
  p.x0 = spec.x0;
  auto counter = std::make_shared<std::atomic<long>>(0);
  p.evaluate = [spec = run_spec, counter](std::span<const double> x, const EvalContext& ctx) {
    const fs::path root = spec.workdir;
    fs::create_directories(root);
    const fs::path dir =
        root / ("eval-" + std::to_string(getpid()) + "-" + std::to_string((*counter)++));
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
      std::ofstream out(dir / "design.in");
      out << format_design(Vec(x.begin(), x.end()), spec.n_obj, spec.n_ineq, spec.n_eq);
      if (!out) throw std::runtime_error("cannot write " + (dir / "design.in").string());
    }
    const int status = run_program(spec, dir, ctx);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      const std::string how = WIFEXITED(status)
                                  ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                  : "died of signal " + std::to_string(WTERMSIG(status));
      throw std::runtime_error("'" + spec.program + "' " + how + " in " + dir.string() + ": " +
                               tail_of(dir / "log.txt"));
    }
    if (!fs::exists(dir / "result.out"))
      throw std::runtime_error("'" + spec.program + "' wrote no result.out in " + dir.string());
    Outcome o = parse_result(read_file(dir / "result.out"), spec.n_obj, spec.n_ineq, spec.n_eq);
    if (spec.keep)
      o.artifact = dir.string();
    else
      fs::remove_all(dir);
    return o;
  };
  validate(p);
  return p;
}

ExecSpec load_exec_spec(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "problem file '" << path << "' line " << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(os.str());
  }
  auto where = [&](const std::string& key) {
    const auto* n = t.get(key);
    std::string s = "problem file '" + path + "'";
    if (n) s += " line " + std::to_string(n->source().begin.line);
    return s + ", key '" + key + "'";
  };
  const std::vector<std::string> known = {"program",    "args",         "lower",      "upper",
                                          "objectives", "inequalities", "equalities", "x0",
                                          "workdir",    "keep"};
  for (const auto& [k, v] : t) {
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
      throw std::invalid_argument(where(std::string(k.str())) + ": unknown key");
  }
  const fs::path base = fs::path(path).parent_path();
  ExecSpec s;
  auto str = [&](const std::string& key, bool required) -> std::optional<std::string> {
    if (!t.contains(key)) {
      if (required)
        throw std::invalid_argument("problem file '" + path + "': '" + key + "' missing");
      return std::nullopt;
    }
    const auto v = t[key].value<std::string>();
    if (!v) throw std::invalid_argument(where(key) + ": expected a string");
    return v;
  };
  auto vec = [&](const std::string& key, bool required) -> std::optional<Vec> {
    if (!t.contains(key)) {
      if (required)
        throw std::invalid_argument("problem file '" + path + "': '" + key + "' missing");
      return std::nullopt;
    }
    const auto* arr = t[key].as_array();
    if (!arr) throw std::invalid_argument(where(key) + ": expected an array of numbers");
    Vec out;
    for (const auto& e : *arr) {
      const auto d = e.value<double>();
      if (!d) throw std::invalid_argument(where(key) + ": expected an array of numbers");
      out.push_back(*d);
    }
    return out;
  };
  auto count = [&](const std::string& key, std::size_t dflt) -> std::size_t {
    if (!t.contains(key)) return dflt;
    const auto v = t[key].value<std::int64_t>();
    if (!v || *v < 0) throw std::invalid_argument(where(key) + ": expected a count >= 0");
    return static_cast<std::size_t>(*v);
  };
  s.program = *str("program", true);
  // A program named with a folder is relative to the problem file; a bare name is looked up on
  // PATH.
  if (s.program.find('/') != std::string::npos && fs::path(s.program).is_relative())
    s.program = fs::absolute(base / s.program).lexically_normal().string();
  if (t.contains("args")) {
    const auto* arr = t["args"].as_array();
    if (!arr) throw std::invalid_argument(where("args") + ": expected an array of strings");
    for (const auto& e : *arr) {
      const auto v = e.value<std::string>();
      if (!v) throw std::invalid_argument(where("args") + ": expected an array of strings");
      s.args.push_back(*v);
    }
  }
  s.lower = *vec("lower", true);
  s.upper = *vec("upper", true);
  s.n_obj = count("objectives", 1);
  s.n_ineq = count("inequalities", 0);
  s.n_eq = count("equalities", 0);
  s.x0 = vec("x0", false);
  if (auto w = str("workdir", false))
    s.workdir = fs::absolute(base / *w).lexically_normal().string();
  if (t.contains("keep")) {
    const auto v = t["keep"].value<bool>();
    if (!v) throw std::invalid_argument(where("keep") + ": expected true or false");
    s.keep = *v;
  }
  if (s.lower.size() != s.upper.size())
    throw std::invalid_argument("problem file '" + path + "': lower has " +
                                std::to_string(s.lower.size()) + " values, upper " +
                                std::to_string(s.upper.size()));
  return s;
}

}  // namespace hullopt::opt
