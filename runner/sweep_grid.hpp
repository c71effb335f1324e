// runner sweep: the grid of points that the --vary options define.
#pragma once

#include <string>
#include <vector>

namespace strand::runner {

// The fields of text between separators, empty ones included ("a::b" -> a, "", b).
std::vector<std::string> split(const std::string& text, char separator);

// One --vary option: the key and its values as TOML text. Throws InputError for a malformed
// LIST (empty, count 0, a log range through zero, ...).
struct Vary {
  std::string option;  // as given: "time.dt=log:1e-3:1e-1:3"
  std::string key;
  std::vector<std::string> values;
};

Vary parse_vary(const std::string& option);

// One point of the grid: its folder's name and the --vary values it takes.
struct Point {
  std::string name;                      // "p0001"
  std::vector<std::string> assignments;  // KEY=VALUE, one per --vary
  std::vector<std::string> values;
  std::string hash;  // of the resolved configuration (DIR/sweep.points)
};

// The points: the Cartesian product of the lists in the order of the --vary options, the last
// varying fastest, or with zip the lists paired element by element (they must be equally long).
// Throws InputError.
std::vector<Point> make_points(const std::vector<Vary>& varies, bool zip);

}  // namespace strand::runner
