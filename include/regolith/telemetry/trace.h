// An accelerometer trace, read from the project's own trace files (`# regolith trace v1`, written
// by `predict --trajectory` and the DEM, read with no flags) or from any CSV with a header whose
// columns, units, signal and sign convention the caller names. Whatever the input, the trace
// holds the kinematic acceleration d^2z/dt^2 along the downward vertical in m/s^2 (DESIGN.md).
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace regolith::telemetry {

// Bad or unusable input, with one line naming the field, its value and what is accepted. The CLI
// turns it into exit status 2.
struct TraceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr double kStandardGravity = 9.80665;   // [m/s^2], the unit "g" of --accel-unit

enum class Signal {
  kinematic,        // d^2z/dt^2, what a simulation gives (free fall: g downward)
  specific_force,   // what an accelerometer reads: 0 in free fall, +g on an up axis at rest
};
enum class Positive { down, up };            // where the column's positive sign points
enum class Axis { single, x, y, z, norm };   // single: --columns TIME,ACCEL

// How to read a foreign CSV. For the project's own format every field stays unset (an error
// otherwise: a trace v1 file says all of this itself).
struct ReadOptions {
  std::vector<std::string> columns;      // TIME,ACCEL or TIME,AX,AY,AZ (header names)
  Axis axis = Axis::single;              // with four columns: the vertical one, or norm
  std::optional<double> time_scale_s;    // seconds per time unit (1 or 1e-3)
  std::optional<double> accel_scale_mps2;   // m/s^2 per acceleration unit (1 or 9.80665)
  std::optional<Signal> signal;          // no default for a foreign file
  std::optional<Positive> positive;      // no default for a foreign file
  std::optional<double> gravity_mps2;    // the body's gravity (converts specific force)
  int max_gap_samples = 3;               // a step longer than this many median intervals is a gap
};

// Sets one of the reading choices from its name, as the command line's flags and the Python
// keywords spell them: field "signal" (kinematic, specific-force), "positive" (down, up),
// "axis" (x, y, z, norm), "time-unit" (s, ms) or "accel-unit" (m/s2 or m/s^2, g = 9.80665
// m/s^2); specific_force with an underscore is read too. Throws TraceError "--FIELD = TEXT is not
// accepted: use ..." for any other text (std::invalid_argument for an unknown field).
void set_reading_choice(ReadOptions& opt, const std::string& field, const std::string& text);

struct Trace {
  std::string source;                    // file name, for messages
  bool own_format = false;               // `# regolith trace v1`
  std::vector<double> t_s;               // strictly increasing
  std::vector<double> a_mps2;            // kinematic, positive down
  std::vector<double> lateral1_mps2, lateral2_mps2;   // 3-axis input: the two other axes
  std::vector<double> z_m, v_mps;        // own format only: its z and v columns
  std::optional<double> gravity_mps2, diameter_m, mass_kg, froude;   // own format metadata
  std::string signal_text;               // how the column was read, for the method string
  std::size_t clipped_runs = 0;          // runs of >= 3 equal samples at a column's extreme
  std::vector<std::string> warnings;
};

// Parses a whole file's text. Throws TraceError naming the line and field for: missing columns,
// empty, non-numeric or non-finite cells, time stamps that do not increase strictly, gaps longer
// than max_gap_samples median intervals, fewer than 16 rows, and flags that do not apply.
Trace parse_trace(std::string_view text, const std::string& source, const ReadOptions& opt);
Trace read_trace_file(const std::string& path, const ReadOptions& opt);

// Unit slips caught before any measurement, at the body's gravity `g` and the diameter `D`: a
// time column in ms read as s, an acceleration in g read as m/s^2. Throws TraceError naming the
// likely unit. Nothing to check for a trace v1 file (it states its units).
void check_unit_slips(const Trace& tr, const ReadOptions& opt, double g, double D);

// Gravity, diameter or mass for a trace: `given` by the caller (a flag, a keyword) or `stated` by
// a trace v1 file's metadata. Either alone is taken; given both, they must agree to 1e-12
// relative (the file states its numbers exactly). Throws TraceError naming `field` (as the
// caller spells it: "--gravity", "gravity=") for a given value that is not > 0 and finite, one
// that disagrees with the file's, or neither when `required`; else nothing when neither.
std::optional<double> given_or_stated(const std::string& field, std::optional<double> given,
                                      std::optional<double> stated, const std::string& unit, bool required);

// A trace from samples already in memory (a notebook's arrays): time `t` in the time unit and
// one acceleration column, or the three axes x, y, z, in the acceleration unit, read with a
// foreign CSV's options (opt.columns unused; opt.axis picks among three axes) and the same
// conversions and checks; a message names a row "SOURCE element i" (from 0).
Trace trace_from_samples(const std::vector<double>& t, const std::vector<std::vector<double>>& axes,
                         const ReadOptions& opt, const std::string& source);

}  // namespace regolith::telemetry
