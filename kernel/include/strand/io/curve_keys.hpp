// The configuration keys of the initial curves, [curve] or [[filament]] tables: declared here,
// next to the curve reader (strand/geometry/curve.hpp) that uses them, and apart from the
// schema engine (strand/io/config.hpp), which holds no key list.
#pragma once

#include <string>
#include <vector>

#include "strand/api.hpp"

namespace strand {

class Config;
class ConfigSpec;

// The 2-D/3-D initial-curve keys, in either of two forms: [curve] x, y (z), points, period, shift
// for one curve, or one [[filament]] table per curve with the same keys (in each table x, y (z)
// or points; period and shift may be absent). The formulas and points are may_be_absent;
// instead the spec gets require_curves(config, dimension) as a check, so validate() demands
// exactly one form and, in each of its tables, either every formula or the points.
STRAND_API void declare_curve_keys(ConfigSpec& spec, int dimension);
// Exactly one form of the initial curves is given. Throws InputError
//   "<file>: give the initial curve as [curve] (x, y or points) or as one or more [[filament]]
//     tables" (x, y, z in 3-D) when neither is,
//   "<file>:<line>: [curve] and [[filament]] both given; use one form" when a [curve] formula
//     (x, y or z) and [[filament]] tables are both given (the line is the formula's), and
//   "<file>: missing required key 'curve.x' (<doc>)" for [curve] without one of its formulas
//     (a [curve] section written in the file counts as choosing that form), and likewise
//     "<file>:<line>: missing required key 'filament[2].x' (<doc>)" for a table,
//   "<file>:<line>: curve.x and curve.points both given; give the curve's formulas or its points".
// A [curve] holding only defaults or period/shift next to [[filament]] tables is not a conflict
// (the resolved config of a [[filament]] run has curve.period = 1.0). declare_curve_keys makes
// validate() run it; calling it again is harmless.
STRAND_API void require_curves(const Config& config, int dimension);
// The config tables of the initial curves: {"curve"} for the one-curve form, or
// {"filament.1", "filament.2", ...} for [[filament]] tables (call require_curves first: it
// checks that exactly one form is given).
STRAND_API std::vector<std::string> curve_tables(const Config& config);
// The period P of alpha shared by every curve: grid.period, or the curves' own period keys,
// which must all agree (an InputError names the one that differs); 1 when none is given.
STRAND_API double curve_period(const Config& config);

}  // namespace strand
