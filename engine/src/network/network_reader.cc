// Reads kron-network/1 JSON with nlohmann's SAX interface: a million-bus feeder is
// streamed into the Network without building a JSON document in memory.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

using Value = std::variant<std::monostate, double, std::string, bool>;
using Fields = std::vector<std::pair<std::string, Value>>;

// Line number of a byte offset, for syntax errors.
size_t LineOf(const std::string& path, size_t offset) {
  std::ifstream in(path, std::ios::binary);
  size_t line = 1;
  char c;
  for (size_t i = 0; i < offset && in.get(c); ++i)
    if (c == '\n') ++line;
  return line;
}

class NetworkSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  NetworkSax(Network* net, const std::string& path) : net_(net), path_(path) {}

  bool null() override { return Scalar(Value{}); }
  bool boolean(bool v) override { return Scalar(v); }
  bool number_integer(number_integer_t v) override { return Scalar(double(v)); }
  bool number_unsigned(number_unsigned_t v) override { return Scalar(double(v)); }
  bool number_float(number_float_t v, const string_t&) override { return Scalar(v); }
  bool string(string_t& v) override { return Scalar(v); }
  bool binary(binary_t&) override { return Scalar(Value{}); }

  bool start_object(std::size_t) override {
    ++depth_;
    if (depth_ == 3 && in_array_) fields_.clear();
    return true;  // nested objects deeper down are skipped
  }
  bool end_object() override {
    if (depth_ == 3 && in_array_) Element();
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    if (depth_ == 2 && (section_ == kBuses || section_ == kLines)) in_array_ = true;
    return true;
  }
  bool end_array() override {
    if (depth_ == 2) in_array_ = false;
    --depth_;
    return true;
  }
  bool key(string_t& k) override {
    if (depth_ == 1) {
      key_ = k;
      section_ = k == "buses" ? kBuses : k == "lines" ? kLines : kOther;
    } else if (depth_ == 3 && in_array_) {
      key_ = k;
    }
    return true;
  }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    if (auto p = what.find("]: "); p != std::string::npos) what = what.substr(p + 3);
    throw Error(path_ + ":" + std::to_string(LineOf(path_, position)) +
                ": JSON syntax error near '" + token + "': " + what);
  }

  const std::string& format() const { return format_; }
  bool saw_buses() const { return saw_buses_; }
  bool saw_lines() const { return saw_lines_; }

 private:
  enum Section { kNone, kBuses, kLines, kOther };

  bool Scalar(const Value& v) {
    if (depth_ == 1) Header(v);
    else if (depth_ == 3 && in_array_) fields_.emplace_back(key_, v);
    return true;
  }

  std::string Where() const {
    const size_t i = section_ == kBuses ? net_->buses.size() : net_->lines.size();
    return path_ + ": " + (section_ == kBuses ? "buses[" : "lines[") + std::to_string(i) +
           "]";
  }

  double Number(const Value& v, const std::string& key, const std::string& where) const {
    if (const double* d = std::get_if<double>(&v)) {
      if (!std::isfinite(*d)) throw Error(where + ": '" + key + "' is not a finite number");
      return *d;
    }
    throw Error(where + ": '" + key + "' must be a number");
  }
  std::string Text(const Value& v, const std::string& key, const std::string& where) const {
    if (const std::string* s = std::get_if<std::string>(&v)) return *s;
    if (const double* d = std::get_if<double>(&v)) {
      std::ostringstream o;
      o << *d;
      return o.str();
    }
    throw Error(where + ": '" + key + "' must be a string");
  }

  void Header(const Value& v) {
    const std::string where = path_ + ": top level";
    if (key_ == "format") format_ = Text(v, key_, where);
    else if (key_ == "name") net_->name = Text(v, key_, where);
    else if (key_ == "base_mva") net_->base_mva = Number(v, key_, where);
    else if (key_ == "base_kv") net_->base_kv = Number(v, key_, where);
    else if (key_ == "frequency_hz") net_->frequency_hz = Number(v, key_, where);
  }

  void Element() {
    std::string where = Where();
    if (section_ == kBuses) {
      saw_buses_ = true;
      Bus b;
      bool has_id = false;
      for (auto& [k, v] : fields_) {
        if (k == "id") { b.id = Text(v, k, where); has_id = true; }
        else if (k == "p_load") b.p_load = Number(v, k, where);
        else if (k == "q_load") b.q_load = Number(v, k, where);
        else if (k == "rating") b.rating = Number(v, k, where);
        else if (std::holds_alternative<double>(v)) b.extra.emplace_back(k, Number(v, k, where));
      }
      if (!has_id) throw Error(where + ": bus has no 'id'");
      where += " (bus '" + b.id + "')";
      if (b.rating < 0) throw Error(where + ": rating must be >= 0, got " + std::to_string(b.rating));
      const size_t index = net_->buses.size();
      if (!net_->bus_index.emplace(b.id, index).second)
        throw Error(where + ": duplicate bus id '" + b.id + "'");
      net_->buses.push_back(std::move(b));
    } else {
      saw_lines_ = true;
      Line l;
      std::string from, to;
      bool has_x = false;
      for (auto& [k, v] : fields_) {
        if (k == "from") from = Text(v, k, where);
        else if (k == "to") to = Text(v, k, where);
        else if (k == "r") l.r = Number(v, k, where);
        else if (k == "x") { l.x = Number(v, k, where); has_x = true; }
        else if (std::holds_alternative<double>(v)) l.extra.emplace_back(k, Number(v, k, where));
      }
      where += " (" + from + "–" + to + ")";
      if (from.empty() || to.empty()) throw Error(where + ": line needs 'from' and 'to'");
      if (!has_x) throw Error(where + ": line has no reactance 'x'");
      if (!(l.x > 0)) throw Error(where + ": reactance x must be > 0, got " + std::to_string(l.x));
      if (l.r < 0) throw Error(where + ": resistance r must be >= 0, got " + std::to_string(l.r));
      if (from == to) throw Error(where + ": line connects bus '" + from + "' to itself");
      l.from = net_->BusIndex(from, where);
      l.to = net_->BusIndex(to, where);
      net_->lines.push_back(std::move(l));
    }
  }

  Network* net_;
  std::string path_;
  int depth_ = 0;
  Section section_ = kNone;
  bool in_array_ = false;
  std::string key_, format_;
  Fields fields_;
  bool saw_buses_ = false, saw_lines_ = false;
};

}  // namespace

Network ReadNetwork(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open network file");
  Network net;
  net.source = path;
  NetworkSax sax(&net, path);
  // Buses must come before lines (the writer and docs/formats.md say so); a line
  // naming a bus not yet read is reported as an unknown bus.
  nlohmann::json::sax_parse(in, &sax);
  if (sax.format() != "kron-network/1")
    throw Error(path + ": 'format' must be \"kron-network/1\", got \"" + sax.format() + "\"");
  if (net.buses.empty()) throw Error(path + ": network has no buses");
  if (!(net.base_mva > 0)) throw Error(path + ": base_mva must be > 0");
  if (!(net.base_kv > 0)) throw Error(path + ": base_kv must be > 0");
  if (!(net.frequency_hz > 0)) throw Error(path + ": frequency_hz must be > 0");
  return net;
}

}  // namespace kron
