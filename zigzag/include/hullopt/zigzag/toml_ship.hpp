// Ship files: particulars and MMG coefficients in TOML (toml++). Format: docs/zigzag.md.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "hullopt/zigzag/ship.hpp"

namespace hullopt::zigzag {

// A ship file that cannot be used; what() names the file, the line and the key.
struct ShipFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A built-in ship by name ("kvlcc2"); throws ShipFileError for an unknown name.
[[nodiscard]] Ship builtin_ship(std::string_view name);

[[nodiscard]] Ship read_ship_file(const std::filesystem::path& file);
// source_name is used in messages in place of a file name.
[[nodiscard]] Ship parse_ship_toml(std::string_view text, const std::string& source_name);

// The ship as a complete file (no base), which parse_ship_toml reads back to the same values.
[[nodiscard]] std::string to_toml(const Ship& ship);

}  // namespace hullopt::zigzag
