// Reads the CSV of a [[profile]] (docs/formats.md): "t,value" or "t,<bus>,<bus>...".
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>

#include "../assembly/time_series.h"
#include "kron/engine/error.h"
#include "number.h"
#include "regular_file.h"

namespace kron::assembly {

namespace {

constexpr double kLongest = 1e9;  // s: times, offsets and periods stay within 31 years

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string f = line.substr(start, comma == std::string::npos ? comma : comma - start);
    const size_t a = f.find_first_not_of(" \t"), b = f.find_last_not_of(" \t");
    out.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

TimeSeries ReadTimeSeries(const std::string& path) {
  io::RequireRegularFile(path, "the profile");
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the profile");
  TimeSeries s;
  std::string line;
  size_t number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string at = path + ":" + std::to_string(number);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> f = Fields(line);
    if (!header) {
      if (f.size() < 2 || f[0] != "t")
        throw Error(at + ": expected the header \"t,value\" or \"t,<bus>,<bus>...\", got \"" +
                    line.substr(0, 80) + "\"");
      std::set<std::string> seen;
      for (size_t c = 1; c < f.size(); ++c) {
        if (f[c].empty()) throw Error(at + ": column " + std::to_string(c + 1) + " has no name");
        if (!seen.insert(f[c]).second) throw Error(at + ": column '" + f[c] + "' appears twice");
        s.columns.push_back(f[c]);
      }
      header = true;
      s.header_line = number;
      continue;
    }
    if (f.size() != s.columns.size() + 1)
      throw Error(at + ": " + std::to_string(f.size()) + " fields, the header has " +
                  std::to_string(s.columns.size() + 1));
    for (size_t c = 0; c < f.size(); ++c) {
      double v = NAN;
      const char* end = f[c].data() + f[c].size();
      const auto r = std::from_chars(f[c].data(), end, v);
      if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        throw Error(at + ": " + (c == 0 ? std::string("t") : "'" + s.columns[c - 1] + "'") +
                    " is \"" + f[c].substr(0, 40) + "\", not a finite number");
      if (c == 0) {
        if (std::abs(v) > kLongest)
          throw Error(at + ": t = " + io::Num(v) + " s is beyond ±1e9 s (31 years)");
        if (!s.t.empty() && !(v > s.t.back()))
          throw Error(at + ": t = " + io::Num(v) + " s does not increase (the row before has " +
                      io::Num(s.t.back()) + " s)");
        s.t.push_back(v);
      } else {
        s.values.push_back(v);
      }
    }
    s.lines.push_back(number);
  }
  if (!header) throw Error(path + ": empty profile (expected a header \"t,value\")");
  if (s.t.empty()) throw Error(path + ": the profile has no sample");
  return s;
}

}  // namespace kron::assembly
