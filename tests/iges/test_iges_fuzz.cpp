// Mutation fuzzing of the IGES reader: thousands of corrupted variants of a small file that the
// test writes itself (and of the first lines of the shared KVLCC2 file when present). Each
// variant must either read or throw iges::Error; anything else, or a crash, fails.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>

#include "hullopt/iges/iges.hpp"
#include "iges_test_support.hpp"

namespace {

namespace iges = hullopt::iges;
namespace nurbs = hullopt::nurbs;
namespace ht = hullopt::testing;

std::vector<std::string> split_lines(const std::string& bytes) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < bytes.size()) {
    size_t end = bytes.find('\n', start);
    if (end == std::string::npos) end = bytes.size() - 1;
    lines.push_back(bytes.substr(start, end + 1 - start));
    start = end + 1;
  }
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l;
  return out;
}

// One random corruption of `bytes`; `kind` says which, for the failure message.
std::string mutate(const std::string& bytes, std::mt19937& rng, std::string& kind) {
  std::uniform_int_distribution<int> pick(0, 7);
  auto index = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const std::string tokens = "0123456789,;.-+DEH ";
  std::string out = bytes;
  switch (pick(rng)) {
    case 0: {  // a byte becomes any byte
      kind = "byte flip";
      out[index(out.size())] = static_cast<char>(index(256));
      break;
    }
    case 1: {  // a byte becomes a character that means something in IGES
      kind = "token flip";
      out[index(out.size())] = tokens[index(tokens.size())];
      break;
    }
    case 2: {  // a digit becomes another digit: plausible numbers, wrong counts and values
      kind = "digit change";
      for (int tries = 0; tries < 100; ++tries) {
        const size_t at = index(out.size());
        if (out[at] >= '0' && out[at] <= '9') {
          out[at] = static_cast<char>('0' + index(10));
          break;
        }
      }
      break;
    }
    case 3: {  // truncation
      kind = "truncation";
      out.resize(index(out.size()));
      break;
    }
    case 4: {  // delete one to three lines
      kind = "line deletion";
      auto lines = split_lines(out);
      const size_t n = 1 + index(3);
      for (size_t k = 0; k < n && lines.size() > 1; ++k)
        lines.erase(lines.begin() + long(index(lines.size())));
      out = join(lines);
      break;
    }
    case 5: {  // column shift: a character inserted into or removed from one line
      kind = "column shift";
      auto lines = split_lines(out);
      std::string& line = lines[index(lines.size())];
      const size_t at = index(line.size());
      if (index(2) == 0) {
        line.insert(line.begin() + long(at), ' ');
      } else {
        line.erase(line.begin() + long(at));
      }
      out = join(lines);
      break;
    }
    case 6: {  // a line duplicated
      kind = "line duplication";
      auto lines = split_lines(out);
      const size_t at = index(lines.size());
      lines.insert(lines.begin() + long(at), lines[at]);
      out = join(lines);
      break;
    }
    default: {  // two lines swapped
      kind = "line swap";
      auto lines = split_lines(out);
      std::swap(lines[index(lines.size())], lines[index(lines.size())]);
      out = join(lines);
      break;
    }
  }
  return out;
}

// Renumbers every record within its section and rewrites the terminate record's counts, so that
// a line-level corruption gets past the sequence checks to the entity checks and to OCCT.
std::string renumber(const std::string& bytes) {
  auto lines = split_lines(bytes);
  std::map<char, int> seq;
  for (std::string& line : lines) {
    if (line.size() < 81 || std::string("SGDPT").find(line[72]) == std::string::npos) continue;
    char number[16];
    std::snprintf(number, sizeof number, "%7d", ++seq[line[72]] % 10000000);
    line.replace(73, 7, number);
  }
  for (std::string& line : lines) {
    if (line.size() >= 81 && line[72] == 'T') {
      char t[48];
      std::snprintf(t, sizeof t, "S%7dG%7dD%7dP%7d", seq['S'], seq['G'], seq['D'], seq['P']);
      line.replace(0, 32, t);
    }
  }
  return join(lines);
}

struct Tally {
  int read = 0;
  int rejected = 0;
  std::map<std::string, int> reasons;  // the problem, up to its first ':' or '('
};

std::string reason(const std::string& what, const std::filesystem::path& file) {
  std::string r = what.substr(std::min(what.size(), file.string().size() + 2));
  const size_t colon = r.find(": ");
  if (colon != std::string::npos) r = r.substr(colon + 2);
  r = r.substr(0, r.find_first_of(";("));
  for (char& c : r) {
    if (c >= '0' && c <= '9') c = '#';
  }
  return r;
}

// Runs `n` variants of `base`; a variant may also get a second mutation.
Tally fuzz(const std::string& base, int n, unsigned seed, const std::filesystem::path& file) {
  std::mt19937 rng(seed);
  Tally tally;
  for (int v = 0; v < n; ++v) {
    std::string kind, kind2;
    std::string bytes = mutate(base, rng, kind);
    if (rng() % 4 == 0) {
      bytes = mutate(bytes, rng, kind2);
      kind += " + " + kind2;
    }
    if (rng() % 3 == 0) {
      bytes = renumber(bytes);
      kind += ", renumbered";
    }
    ht::spit(file, bytes);
    try {
      const iges::IgesModel model = iges::read_iges(file);
      EXPECT_EQ(model.patches.size(), model.reversed.size());
      EXPECT_FALSE(model.patches.empty());
      ++tally.read;
    } catch (const iges::Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << "variant " << v << ": " << what;
      EXPECT_EQ(what.rfind(file.string(), 0), 0u) << "variant " << v << ": " << what;
      ++tally.rejected;
      ++tally.reasons[reason(what, file)];
    } catch (const std::exception& e) {
      ADD_FAILURE() << "variant " << v << " (" << kind << ", seed " << seed
                    << ") threw a non-iges error: " << e.what();
    } catch (...) {
      ADD_FAILURE() << "variant " << v << " (" << kind << ", seed " << seed
                    << ") threw an unknown exception";
    }
  }
  return tally;
}

TEST(IgesFuzz, CorruptedVariantsOfAWrittenFileReadOrFailCleanly) {
  std::mt19937 rng(99);
  hullopt::testing::RandomSpec small;
  small.max_degree = 3;
  small.max_extra_poles = 2;
  nurbs::Patch plain;
  plain.surface = ht::random_surface(rng, small);
  const std::vector<nurbs::Patch> patches{plain, ht::trimmed_patch(rng, true)};
  const auto dir = ht::temp_dir();
  const auto base_file = dir / "fuzz_base.igs";
  iges::write_iges(base_file, patches, ht::in_unit(iges::Unit::millimetre));
  const std::string base = ht::slurp(base_file);
  ASSERT_EQ(iges::read_iges(base_file).patches.size(), 2u);

  const auto t0 = std::chrono::steady_clock::now();
  const Tally tally = fuzz(base, 3000, 1234, dir / "fuzz_variant.igs");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "3000 variants: " << tally.read << " read, " << tally.rejected << " rejected, "
            << seconds << " s\n";
  for (const auto& [why, n] : tally.reasons) std::cout << "  " << n << " x " << why << "\n";
  EXPECT_EQ(tally.read + tally.rejected, 3000);
  EXPECT_GT(tally.rejected, 0);
  EXPECT_GT(tally.read, 0);  // some corruptions are harmless (a comment, a digit of a value)
}

TEST(IgesFuzz, CorruptedHeadOfTheKvlcc2File) {
  const auto file = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / "kvlcc2" /
                    "ship_kvlcc2.igs";
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << file << " is absent (the shared reference folder is only in CI and developer "
                 << "checkouts)";
  }
  // The first 400 lines: the start, global and directory sections and the first parameters.
  const auto lines = split_lines(ht::slurp(file));
  const std::string head =
      join({lines.begin(), lines.begin() + std::min<long>(400, long(lines.size()))});
  const Tally tally = fuzz(head, 300, 4321, ht::temp_dir() / "fuzz_kvlcc2_head.igs");
  EXPECT_EQ(tally.read + tally.rejected, 300);
}

// The whole file, fewer variants (about 0.1 s each): corruptions deep in real trim data.
TEST(IgesFuzz, CorruptedVariantsOfTheKvlcc2File) {
  const auto file = std::filesystem::path(HULLOPT_SHARED_DIR) / "reference" / "hulls" / "kvlcc2" /
                    "ship_kvlcc2.igs";
  if (!std::filesystem::exists(file)) {
    GTEST_SKIP() << file << " is absent (the shared reference folder is only in CI and developer "
                 << "checkouts)";
  }
  const Tally tally = fuzz(ht::slurp(file), 60, 777, ht::temp_dir() / "fuzz_kvlcc2.igs");
  std::cout << "60 KVLCC2 variants: " << tally.read << " read, " << tally.rejected << " rejected\n";
  for (const auto& [why, n] : tally.reasons) std::cout << "  " << n << " x " << why << "\n";
  EXPECT_EQ(tally.read + tally.rejected, 60);
}

}  // namespace
