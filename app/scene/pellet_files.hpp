// Pellet state files that other tools read and write: a LIGGGHTS/LAMMPS data file of
// `atom_style granular` (what `read_data` takes: a header with "N atoms" and the box, an Atoms
// section "atom-ID atom-type diameter density x y z [ix iy iz]" and an optional Velocities
// section "atom-ID vx vy vz wx wy wz"), and a CSV with a header naming the columns
// id, x, y, z, vx, vy, vz, wx, wy, wz, d, rho (SI units, any order). Reading validates every line
// and throws InputError naming the file and line; writing uses 17 significant digits, so that
// reading back gives the same doubles.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dem/core/vec3.hpp"

namespace fz::coupling {

enum class PelletFormat { Liggghts, Csv };

// "liggghts" or "csv"; nullopt otherwise.
std::optional<PelletFormat> parse_pellet_format(std::string_view name);
const char* format_name(PelletFormat f);

struct PelletRecord {
  std::uint64_t id = 0;
  dem::Vec3 x = dem::Vec3::Zero();  // centre [m]
  dem::Vec3 v = dem::Vec3::Zero();  // velocity [m/s]
  dem::Vec3 w = dem::Vec3::Zero();  // angular velocity [rad/s]
  double diameter = 0;              // [m]
  double density = 0;               // [kg/m^3]
  std::size_t line = 0;             // 1-based line of the file it came from (0: not from a file)

  double mass() const;  // solid sphere [kg]
};

// The box a LIGGGHTS data file declares (xlo xhi, ylo yhi, zlo zhi) [m].
struct PelletBox {
  dem::Vec3 lo = dem::Vec3::Zero(), hi = dem::Vec3::Zero();
};

struct PelletTable {
  std::vector<PelletRecord> pellets;
  std::optional<PelletBox> box;  // LIGGGHTS files only
  std::filesystem::path file;    // where it was read from
};

// Throws InputError ("FILE:LINE: what is wrong") for a missing or unreadable file, a missing
// column, a row of the wrong length, a count that differs from the header's, a repeated id, a
// non-finite value, a diameter or density that is not positive.
PelletTable read_pellet_file(const std::filesystem::path& file, PelletFormat format);

// Writes the table (LIGGGHTS: box from table.box, else the pellets' extent plus one diameter).
// Throws std::runtime_error when the file cannot be written.
void write_pellet_file(const std::filesystem::path& file, PelletFormat format,
                       const PelletTable& table);

}  // namespace fz::coupling
