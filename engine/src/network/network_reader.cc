// Reads kron-network/1 JSON. One class turns the document's events (keys, numbers,
// strings, the starts and ends of objects and arrays) into the Network and makes every
// check of the format; simdjson parses the document (with the SIMD kernels of the
// machine it runs on) and a walk of it feeds the class, at several hundred MB/s. When
// simdjson refuses the text, nlohmann's SAX parser feeds the same class from the start,
// and its message (with the line) is the refusal: every input gets the answer of the
// reference parser, only faster (tests/fuzz/fuzz_network_json.cc compares the two).
#include "network_json.h"

#include <fcntl.h>
#include <simdjson.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "../io/regular_file.h"
#include "kron/engine/error.h"
#include "kron/engine/network.h"
#include "lowercase.h"

namespace kron {
namespace {

// The events of a kron-network/1 document into a Network, with every check of the format.
class NetworkEvents {
 public:
  NetworkEvents(Network* net, const std::string& path) : net_(net), path_(path) {}

  bool Null() { return Fail("null"); }
  bool Boolean() { return Fail("true/false"); }
  bool String(std::string_view v) {
    if (depth_ == 1) {
      if (name_ == kFormat)
        format_.assign(v);
      else if (name_ == kNameKey)
        net_->name.assign(v);
    } else if (InElement()) {
      if (name_ == kId && section_ == kBuses)
        bus_.id.assign(v), has_id_ = true, net_->bus_index.Prefetch(v);  // inserted at the end
      else if (name_ == kLoadShape && section_ == kBuses)
        bus_shape_.assign(v);
      else if (name_ == kNameKey && section_ == kShapes)
        shape_.name.assign(v);
      else if (name_ == kFrom && section_ == kLines)
        from_.assign(v);
      else if (name_ == kTo && section_ == kLines)
        to_.assign(v);
      else if (name_ == kId || name_ == kFrom || name_ == kTo || !IsNumericKey())
        return true;
      else
        throw Error(Where() + ": '" + key_ + "' must be a number");
    }
    return true;
  }
  bool StartObject() {
    ++depth_;
    if (InElement()) StartElement();
    return true;  // nested objects deeper down are skipped
  }
  bool EndObject() {
    if (InElement()) EndElement();
    --depth_;
    return true;
  }
  // `count`: the array's length when the parser knows it (simdjson does), to size the
  // network's arrays once.
  bool StartArray(size_t count = 0) {
    ++depth_;
    if (depth_ == 2 && (section_ == kBuses || section_ == kLines || section_ == kShapes))
      in_array_ = true;
    if (depth_ == 2 && section_ == kBuses) net_->buses.reserve(count), net_->bus_index.Reserve(count);
    if (depth_ == 2 && section_ == kLines) net_->lines.reserve(count);
    return true;
  }
  bool EndArray() {
    if (depth_ == 2) in_array_ = false;
    --depth_;
    return true;
  }
  bool Key(std::string_view k) {
    if (depth_ == 1) {
      key_.assign(k), name_ = NameOf(k);
      section_ = k == "buses"         ? kBuses
                 : k == "lines"       ? kLines
                 : k == "load_shapes" ? kShapes
                                      : kOther;
    } else if (InElement()) {
      key_.assign(k), name_ = NameOf(k);
    }
    return true;
  }

  const std::string& format() const { return format_; }

  bool Number(double v) {
    if (depth_ == 1) {
      if (name_ == kBaseMva)
        net_->base_mva = v;
      else if (name_ == kBaseKv)
        net_->base_kv = v;
      else if (name_ == kFrequencyHz)
        net_->frequency_hz = v;
      return true;
    }
    if (section_ == kShapes && depth_ == 4) {  // an element of "t" or "mult"
      if (!std::isfinite(v)) throw Error(Where() + ": '" + key_ + "' has a value that is not finite");
      if (name_ == kT) shape_.t.push_back(v);
      if (name_ == kMult) shape_.mult.push_back(v);
      return true;
    }
    if (!InElement()) return true;
    if (!std::isfinite(v)) throw Error(Where() + ": '" + key_ + "' is not a finite number");
    if (section_ == kShapes) {
      if (name_ == kPeriod) shape_.period = v;
      if (name_ == kInterval) interval_ = v;
      return true;
    }
    if (section_ == kBuses) {
      if (name_ == kPLoad)
        bus_.p_load = v;
      else if (name_ == kQLoad)
        bus_.q_load = v;
      else if (name_ == kRating)
        bus_.rating = v;
      else if (name_ == kId)
        bus_.id = NumericId(v), has_id_ = true, net_->bus_index.Prefetch(bus_.id);
      else
        bus_.extra.emplace_back(key_, v);
    } else {
      if (name_ == kR)
        line_.r = v;
      else if (name_ == kX)
        line_.x = v, has_x_ = true;
      else if (name_ == kFrom)
        from_ = NumericId(v);
      else if (name_ == kTo)
        to_ = NumericId(v);
      else
        line_.extra.emplace_back(key_, v);
    }
    return true;
  }

 private:
  enum Section { kNone, kBuses, kLines, kShapes, kOther };
  // The keys the format knows, told apart once per key (not by comparing the key with
  // each name in turn at every value).
  enum Name {
    kUnknown, kFormat, kNameKey, kBaseMva, kBaseKv, kFrequencyHz, kId, kLoadShape, kFrom, kTo,
    kPLoad, kQLoad, kRating, kR, kX, kT, kMult, kPeriod, kInterval
  };
  static Name NameOf(std::string_view k) {
    switch (k.size()) {
      case 1: return k == "r" ? kR : k == "x" ? kX : k == "t" ? kT : kUnknown;
      case 2: return k == "id" ? kId : k == "to" ? kTo : kUnknown;
      case 4: return k == "name" ? kNameKey : k == "from" ? kFrom : k == "mult" ? kMult : kUnknown;
      case 6:
        return k == "format"   ? kFormat
               : k == "p_load" ? kPLoad
               : k == "q_load" ? kQLoad
               : k == "rating" ? kRating
               : k == "period" ? kPeriod
                               : kUnknown;
      case 7: return k == "base_kv" ? kBaseKv : kUnknown;
      case 8: return k == "base_mva" ? kBaseMva : k == "interval" ? kInterval : kUnknown;
      case 10: return k == "load_shape" ? kLoadShape : kUnknown;
      case 12: return k == "frequency_hz" ? kFrequencyHz : kUnknown;
      default: return kUnknown;
    }
  }

  bool InElement() const { return depth_ == 3 && in_array_; }
  bool IsNumericKey() const {
    return name_ == kPLoad || name_ == kQLoad || name_ == kRating || name_ == kR || name_ == kX;
  }
  // A value the format does not allow where it matters.
  bool Fail(const char* what) {
    if (depth_ == 1 && (name_ == kBaseMva || name_ == kBaseKv || name_ == kFrequencyHz))
      throw Error(path_ + ": top level: '" + key_ + "' must be a number, got " + what);
    if (InElement() && (IsNumericKey() || name_ == kId || name_ == kFrom || name_ == kTo))
      throw Error(Where() + ": '" + key_ + "' must not be " + what);
    return true;
  }

  std::string Where() const {
    if (section_ == kShapes)
      return path_ + ": load_shapes[" + std::to_string(net_->load_shapes.size()) + "]" +
             (shape_.name.empty() ? "" : " ('" + shape_.name + "')");
    const size_t i = section_ == kBuses ? net_->buses.size() : net_->lines.size();
    std::string w =
        path_ + ": " + (section_ == kBuses ? "buses[" : "lines[") + std::to_string(i) + "]";
    if (section_ == kBuses && has_id_) w += " (bus '" + bus_.id + "')";
    if (section_ == kLines && !from_.empty() && !to_.empty()) w += " (" + from_ + "–" + to_ + ")";
    return w;
  }

  // A bus id written as a number: a whole number of at most 15 digits (exact in a double),
  // as its digits (the fuzzer found "id": 666…6, 6.7e66, cast to long).
  std::string NumericId(double v) const {
    if (!(std::abs(v) < 1e15 && v == std::floor(v)))
      throw Error(Where() + ": '" + key_ + "' = " + std::to_string(v) +
                  " is not a bus id (a string, or a whole number of at most 15 digits)");
    return std::to_string(static_cast<long long>(v));
  }

  size_t Index(const std::string& id, size_t hint) const {
    const size_t i = net_->bus_index.Find(id, hint);
    if (i == IdIndex::npos) throw Error(Where() + ": unknown bus '" + id + "'");
    return i;
  }

  void StartElement() {
    bus_ = Bus{};
    line_ = Line{};
    shape_ = LoadShape{};
    bus_shape_.clear();
    interval_ = 0;
    from_.clear();
    to_.clear();
    has_id_ = has_x_ = false;
  }

  void EndElement() {
    // Messages are built only on failure: this runs once per bus and line.
    if (section_ == kShapes) {
      EndShape();
    } else if (section_ == kBuses) {
      if (!has_id_) throw Error(Where() + ": bus has no 'id'");
      if (!bus_shape_.empty()) {
        auto it = shape_index_.find(bus_shape_);
        if (it == shape_index_.end())
          throw Error(Where() + ": load_shape '" + bus_shape_ +
                      "' is not among the load_shapes (which come before the buses)");
        bus_.load_shape = long(it->second);
      }
      if (bus_.rating < 0)
        throw Error(Where() + ": rating must be >= 0, got " + std::to_string(bus_.rating));
      if (!net_->bus_index.Insert(bus_.id).second)
        throw Error(Where() + ": duplicate bus id '" + bus_.id + "'");
      net_->buses.push_back(std::move(bus_));
    } else if (section_ == kLines) {
      if (from_.empty() || to_.empty()) throw Error(Where() + ": line needs 'from' and 'to'");
      if (!has_x_) throw Error(Where() + ": line has no reactance 'x'");
      if (!(line_.x > 0))
        throw Error(Where() + ": reactance x must be > 0, got " + std::to_string(line_.x));
      if (line_.r < 0)
        throw Error(Where() + ": resistance r must be >= 0, got " + std::to_string(line_.r));
      if (from_ == to_) throw Error(Where() + ": line connects bus '" + from_ + "' to itself");
      // Files list lines along the feeder as often as not: a line's from bus the last
      // line's to bus, its to bus the next one after it (a guess checked first, in order
      // in memory, before the hash table's random probe).
      const size_t last_to = net_->lines.empty() ? 0 : net_->lines.back().to;
      line_.from = Index(from_, last_to);
      line_.to = Index(to_, last_to + 1);
      net_->lines.push_back(std::move(line_));
    }
  }

  // A load shape: named, its multipliers at the times "t" or every "interval" seconds,
  // repeating with "period" (0: held after the last sample).
  void EndShape() {
    LoadShape& s = shape_;
    if (s.name.empty()) throw Error(Where() + ": a load shape needs a 'name'");
    if (s.mult.empty()) throw Error(Where() + ": 'mult' has no value");
    if (interval_ != 0) {
      if (!s.t.empty()) throw Error(Where() + ": give either 't' or 'interval', not both");
      if (!(interval_ > 0)) throw Error(Where() + ": 'interval' must be > 0 s");
      for (size_t k = 0; k < s.mult.size(); ++k) s.t.push_back(double(k) * interval_);
    }
    if (s.t.size() != s.mult.size())
      throw Error(Where() + ": 't' has " + std::to_string(s.t.size()) + " values, 'mult' " +
                  std::to_string(s.mult.size()));
    for (size_t k = 0; k < s.t.size(); ++k)
      if (!(s.t[k] >= 0 && s.t[k] <= 1e9) || (k > 0 && !(s.t[k] > s.t[k - 1])))
        throw Error(Where() + ": 't' must increase from ≥ 0 s to at most 1e9 s (at t[" +
                    std::to_string(k) + "])");
    if (!(s.period >= 0 && s.period <= 1e9) || (s.period > 0 && s.period < s.t.back() - s.t[0]))
      throw Error(Where() + ": 'period' must be 0 (none) or cover the samples, at most 1e9 s");
    if (!shape_index_.emplace(s.name, net_->load_shapes.size()).second)
      throw Error(Where() + ": duplicate load shape name '" + s.name + "'");
    net_->load_shapes.push_back(std::move(s));
  }

  Network* net_;
  std::string path_;
  int depth_ = 0;
  Section section_ = kNone;
  bool in_array_ = false;
  std::string key_, format_;
  Name name_ = kUnknown;  // key_'s
  // The element being read.
  Bus bus_;
  Line line_;
  LoadShape shape_;
  double interval_ = 0;
  std::string bus_shape_;
  std::unordered_map<std::string, size_t> shape_index_;
  std::string from_, to_;
  bool has_id_ = false, has_x_ = false;
};

// nlohmann's SAX parser feeding the events: the reference, whose syntax errors name
// their line.
class ReferenceSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  ReferenceSax(NetworkEvents* events, const std::string& path, std::string_view text)
      : e_(events), path_(path), text_(text) {}
  bool null() override { return e_->Null(); }
  bool boolean(bool) override { return e_->Boolean(); }
  bool number_integer(number_integer_t v) override { return e_->Number(double(v)); }
  bool number_unsigned(number_unsigned_t v) override { return e_->Number(double(v)); }
  bool number_float(number_float_t v, const string_t&) override { return e_->Number(v); }
  bool string(string_t& v) override { return e_->String(v); }
  bool binary(binary_t&) override { return e_->Null(); }
  bool start_object(std::size_t) override { return e_->StartObject(); }
  bool end_object() override { return e_->EndObject(); }
  bool start_array(std::size_t) override { return e_->StartArray(); }
  bool end_array() override { return e_->EndArray(); }
  bool key(string_t& k) override { return e_->Key(k); }
  bool parse_error(std::size_t position, const std::string& token,
                   const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    if (auto p = what.find("]: "); p != std::string::npos) what = what.substr(p + 3);
    const size_t line =
        1 + size_t(std::count(text_.begin(), text_.begin() + long(std::min(position, text_.size())),
                              '\n'));
    throw Error(path_ + ":" + std::to_string(line) + ": JSON syntax error near '" + token +
                "': " + what);
  }

 private:
  NetworkEvents* e_;
  const std::string& path_;
  std::string_view text_;
};

// A string as it stands in the document when it holds no escape (most do), not copied
// into simdjson's buffer of unescaped strings; `text` starts after its opening quote,
// whose closing quote simdjson's first stage has found.
std::optional<std::string_view> Unescaped(const char* text) {
  const char* end = text;
  while (*end != '"' && *end != '\\') ++end;
  if (*end == '\\') return std::nullopt;
  return std::string_view(text, size_t(end - text));
}

// The digits of a number's mantissa (its token up to the exponent).
size_t MantissaDigits(std::string_view token) {
  size_t digits = 0;
  for (char c : token) {
    if (c == 'e' || c == 'E') break;
    digits += c >= '0' && c <= '9';
  }
  return digits;
}

// simdjson's On-Demand iteration, depth first in document order: no parse tree is built
// (the DOM's tape and string copies were about 150 bytes of fresh, zeroed memory per bus
// and per line). Every value is consumed, so that the iteration checks what follows it
// (a value left unread is skipped by depth, and On-Demand then took `["id": 1}, …]` for
// an array): any error, and any text after the root, hands the file to the reference.
void Walk(simdjson::ondemand::value v, NetworkEvents& e) {
  using simdjson::ondemand::json_type;
  switch (v.type()) {
    case json_type::object:
      e.StartObject();
      for (simdjson::ondemand::field field : v.get_object()) {
        const std::optional<std::string_view> key = Unescaped(field.key().raw());
        e.Key(key ? *key : std::string_view(field.unescaped_key()));
        Walk(field.value(), e);
      }
      e.EndObject();
      break;
    case json_type::array: {
      simdjson::ondemand::array a = v.get_array();
      e.StartArray(a.count_elements());
      for (simdjson::ondemand::value x : a) Walk(x, e);
      e.EndArray();
      break;
    }
    case json_type::string: {
      const std::optional<std::string_view> text =
          Unescaped(std::string_view(v.raw_json_token()).data() + 1);
      if (text)
        v.get_raw_json_string().value();  // consumed, not copied
      e.String(text ? *text : std::string_view(v.get_string()));
      break;
    }
    case json_type::number: {
      // Debian's simdjson 3.0.1 misreads mantissas of more than 20 digits on this path
      // (0.30000000000000004441 as 0.1155…, where its DOM does not): a file with one is
      // read by the reference parser (kron's writers write at most 17).
      if (MantissaDigits(v.raw_json_token()) > 19)
        throw simdjson::simdjson_error(simdjson::NUMBER_ERROR);
      // Integers as integers, as the reference parser reads them ("-0" is 0, not −0).
      switch (v.get_number_type()) {
        case simdjson::ondemand::number_type::signed_integer:
          e.Number(double(int64_t(v.get_int64())));
          break;
        case simdjson::ondemand::number_type::unsigned_integer:
          e.Number(double(uint64_t(v.get_uint64())));
          break;
        default:
          e.Number(double(v.get_double()));
      }
      break;
    }
    case json_type::boolean:
      v.get_bool().value();
      e.Boolean();
      break;
    case json_type::null:
      if (!v.is_null()) throw simdjson::simdjson_error(simdjson::INCORRECT_TYPE);
      e.Null();
      break;
  }
}

// A file's bytes, mapped (the page cache's pages, neither copied nor zeroed) when the
// last page leaves simdjson the padding it reads past the end, else copied into a padded
// buffer. The mapping is populated at once: one fault per page of a 168 MB file cost
// 7 % of its first read.
class FileText {
 public:
  explicit FileText(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(path + ": cannot open network file: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      ::close(fd);
      throw Error(path + ": cannot open network file: " + std::strerror(errno));
    }
    size_ = size_t(st.st_size);
    const size_t page = size_t(::sysconf(_SC_PAGESIZE));
    const size_t mapped = (size_ + page - 1) / page * page;
    if (size_ > 0 && mapped - size_ >= simdjson::SIMDJSON_PADDING) {
      void* p = ::mmap(nullptr, mapped, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) map_ = p, mapped_ = mapped;
    }
    if (!map_) {
      copy_ = simdjson::padded_string(size_);
      size_t got = 0;
      for (ssize_t n; got < size_ && (n = ::read(fd, copy_.data() + got, size_ - got)) > 0;)
        got += size_t(n);
      size_ = got;
    }
    ::close(fd);
  }
  ~FileText() {
    if (map_) ::munmap(map_, mapped_);
  }
  FileText(const FileText&) = delete;
  FileText& operator=(const FileText&) = delete;
  const char* data() const { return map_ ? static_cast<const char*>(map_) : copy_.data(); }
  size_t size() const { return size_; }

 private:
  void* map_ = nullptr;
  size_t mapped_ = 0, size_ = 0;
  simdjson::padded_string copy_;
};

// The events of `text` into `net`, by simdjson or by the reference parser.
void Parse(const FileText& text, const std::string& path, bool reference, Network* net,
           std::string* format) {
  if (!reference) {
    try {
      NetworkEvents events(net, path);
      simdjson::ondemand::parser parser;
      simdjson::ondemand::document doc =
          parser.iterate(text.data(), text.size(), text.size() + simdjson::SIMDJSON_PADDING);
      Walk(doc.get_value(), events);
      // Anything after the root value (a second object, a stray bracket) is not JSON:
      // the location is past the end only when nothing follows.
      if (doc.current_location().error() == simdjson::SUCCESS)
        throw simdjson::simdjson_error(simdjson::TRAILING_CONTENT);
      *format = events.format();
      return;
    } catch (const simdjson::simdjson_error&) {
      // Not JSON as simdjson reads it: the reference parser, from the start, says where.
      const std::string source = net->source;
      *net = Network{};
      net->source = source;
    }
  }
  // About 90 bytes per bus and per line in files written by kron.
  net->buses.reserve(text.size() / 180);
  net->lines.reserve(text.size() / 180);
  net->bus_index.Reserve(text.size() / 180);
  NetworkEvents events(net, path);
  ReferenceSax sax(&events, path, std::string_view(text.data(), text.size()));
  nlohmann::json::sax_parse(text.data(), text.data() + text.size(), &sax);
  *format = events.format();
}

}  // namespace

Network ReadNetworkJson(const std::string& path, bool reference) {
  io::RequireRegularFile(path, "network file");
  const FileText text(path);
  Network net;
  net.source = path;
  // Buses must come before lines (the writer and docs/formats.md say so); a line
  // naming a bus not yet read is reported as an unknown bus.
  std::string format;
  Parse(text, path, reference, &net, &format);
  if (format != "kron-network/1")
    throw Error(path + ": 'format' must be \"kron-network/1\", got \"" + format + "\"");
  if (net.buses.empty()) throw Error(path + ": network has no buses");
  if (!(net.base_mva > 0)) throw Error(path + ": base_mva must be > 0");
  if (!(net.base_kv > 0)) throw Error(path + ": base_kv must be > 0");
  if (!(net.frequency_hz > 0)) throw Error(path + ": frequency_hz must be > 0");
  return net;
}

Network ReadNetwork(const std::string& path) { return ReadNetworkJson(path, false); }

Network ReadAnyNetwork(const std::string& path, ImportReport* report) {
  io::RequireRegularFile(path, "network file");
  const std::string ext = Lower(path.substr(
      path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.')));
  Network net = ext == ".m"         ? ReadMatpower(path, report)
                : ext == ".graphml" ? ReadGraphml(path, report)
                : ext == ".dss"     ? ReadOpenDss(path, report)
                                    : ReadNetwork(path);
  CheckNetwork(net);
  return net;
}

}  // namespace kron
