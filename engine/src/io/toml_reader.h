// The helpers of kron's TOML readers (scenarios, sweeps): typed values and selectors
// whose errors name the file and line, and paths relative to the file.
#ifndef KRON_ENGINE_SRC_IO_TOML_READER_H_
#define KRON_ENGINE_SRC_IO_TOML_READER_H_

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "kron/engine/error.h"
#include "kron/engine/scenario.h"
#include "number.h"

namespace kron::io {

class TomlReader {
 public:
  // `path` names the file in messages; relative paths in it resolve against `base`.
  TomlReader(std::string path, std::filesystem::path base)
      : path_(std::move(path)), base_(std::move(base)) {}

  std::string Where(const toml::node& n) const {
    return path_ + ":" + std::to_string(n.source().begin.line);
  }

  [[noreturn]] void Fail(const toml::node& n, const std::string& what) const {
    throw Error(Where(n) + ": " + what);
  }

  double Number(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<double>()) {
      if (!std::isfinite(*v)) Fail(n, "'" + key + "' must be finite");
      return *v;
    }
    Fail(n, "'" + key + "' must be a number");
  }

  double Positive(const toml::node& n, const std::string& key) const {
    const double v = Number(n, key);
    if (!(v > 0)) Fail(n, "'" + key + "' must be > 0, got " + std::to_string(v));
    return v;
  }

  // A path relative to the file's folder.
  std::string Resolve(const std::string& file) const {
    const std::filesystem::path p = file;
    return p.is_absolute() ? p.string() : (base_ / p).string();
  }

  bool Flag(const toml::node& n, const std::string& key) const {
    if (auto v = n.value_exact<bool>()) return *v;  // no conversion from a number
    Fail(n, "'" + key + "' must be true or false");
  }

  std::string Text(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<std::string>()) return *v;
    Fail(n, "'" + key + "' must be a string");
  }

  Selector ReadSelector(const toml::node& n, const std::string& key) const {
    Selector s;
    if (const toml::array* a = n.as_array()) {
      s.kind = Selector::Kind::kIds;
      for (const toml::node& id : *a) s.ids.push_back(Text(id, key + " entry"));
      s.text = "[list of " + std::to_string(s.ids.size()) + " ids]";
      return s;
    }
    if (const toml::table* t = n.as_table()) {
      const toml::node* k = t->get("most_loaded");
      if (t->size() != 1 || !k) Fail(n, "'" + key + "' as a table must be {most_loaded = <count>}");
      const double count = Number(*k, "most_loaded");
      if (!(count >= 1) || count != std::floor(count) || count > 1e15)
        Fail(*k, "'most_loaded' must be a whole number from 1 to the number of buses, not " +
                     io::Num(count));
      s.kind = Selector::Kind::kMostLoaded;
      s.count = size_t(count);
      s.text = "{most_loaded = " + std::to_string(s.count) + "}";
      return s;
    }
    s.text = Text(n, key);
    if (s.text == "all")
      s.kind = Selector::Kind::kAll;
    else if (s.text == "sources")
      s.kind = Selector::Kind::kSources;
    else if (s.text == "loaded")
      s.kind = Selector::Kind::kLoaded;
    else if (s.text == "rest")
      s.kind = Selector::Kind::kRest;
    else
      Fail(n, "'" + key +
                  "' must be \"all\", \"sources\", \"loaded\", \"rest\", {most_loaded = K} or a "
                  "list of bus ids, got \"" +
                  s.text + "\"");
    return s;
  }

  // A parameter rule: a number, a string holding an expression, or (when `tables`) a
  // table of one number per bus id.
  ParamRule Rule(const std::string& key, const toml::node& n, bool tables = false) const {
    ParamRule r{key, "", {}, Where(n)};
    if (const toml::table* t = n.as_table(); t && tables) {
      if (t->empty()) Fail(n, "parameter '" + key + "' has an empty table of bus values");
      for (auto&& [id, v] : *t)
        r.per_bus.emplace_back(std::string(id.str()), Number(v, key + "." + std::string(id.str())));
      r.expression = "{table of " + std::to_string(r.per_bus.size()) + " bus values}";
    } else if (auto v = n.value<double>()) {
      r.expression = Exact(*v);
      if (!std::isfinite(*v)) Fail(n, "parameter '" + key + "' must be finite");
    } else if (auto s = n.value<std::string>()) {
      r.expression = *s;
    } else {
      Fail(n, "parameter '" + key + "' must be a number or an expression string" +
                  std::string(tables ? " or a table {bus_id = number, ...}" : ""));
    }
    return r;
  }

  const toml::table& Table(const toml::node& n, const std::string& key) const {
    if (const toml::table* t = n.as_table()) return *t;
    Fail(n, "'" + key + "' must be a table");
  }

  // The document at path_, or `text` when not null; a syntax error names its line.
  toml::table Parse(const std::string* text) const {
    try {
      return text ? toml::parse(*text, path_) : toml::parse_file(path_);
    } catch (const toml::parse_error& e) {
      throw Error(path_ + ":" + std::to_string(e.source().begin.line) +
                  ": TOML syntax error: " + std::string(e.description()));
    }
  }

  // A whole number from `min` to 10^15.
  size_t Count(const toml::node& n, const std::string& key, double min = 1) const {
    const double v = Number(n, key);
    if (!(v >= min && v <= 1e15 && v == std::floor(v)))
      Fail(n, "'" + key + "' must be a whole number >= " + io::Num(min) + ", got " + io::Num(v));
    return size_t(v);
  }

 protected:
  std::string path_;
  std::filesystem::path base_;
};

}  // namespace kron::io

#endif  // KRON_ENGINE_SRC_IO_TOML_READER_H_
