/// @file
/// The electrical network: buses, lines, per-unit base; its topology and matrices.
///
/// Read from the kron-network/1 JSON format (docs/formats.md). Per unit on the
/// network's base; p_load > 0 is consumption; rating > 0 marks a bus that can host a
/// source. Bus ids are strings.
#ifndef KRON_ENGINE_NETWORK_H_
#define KRON_ENGINE_NETWORK_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace kron {

/// Bus ids to bus indices, the k-th id added having index k: a flat hash table of bus
/// numbers over its own copy of the ids, packed one after the other (about 20 bytes
/// per bus with ids of a few characters).
class IdIndex {
 public:
  static constexpr size_t npos = size_t(-1);
  IdIndex();
  ~IdIndex();
  IdIndex(const IdIndex& other);
  IdIndex& operator=(const IdIndex& other);
  IdIndex(IdIndex&&) noexcept;
  IdIndex& operator=(IdIndex&&) noexcept;  // the moved-from index is empty

  /// The index of `id`, or npos.
  size_t Find(std::string_view id) const;
  /// The same, comparing with the id of index `hint` first (any value: a guess).
  size_t Find(std::string_view id, size_t hint) const;
  /// Adds `id` as index size() unless it is there already: (its index, whether added).
  std::pair<size_t, bool> Insert(std::string_view id);
  /// Starts loading the table's place for `id`, to be found or inserted soon after (the
  /// table is larger than the caches at 10⁶ buses: a probe is a miss).
  void Prefetch(std::string_view id) const;
  void Reserve(size_t n);
  void Clear();
  size_t size() const;
  /// The id of index k < size().
  std::string Id(size_t k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  // null while empty
};

/// Extra numeric keys of a bus or line beyond the fixed ones (for example "E"), in the
/// order read: one pointer where there are none, as on most buses and lines (a vector
/// would be three).
class Attributes {
 public:
  using value_type = std::pair<std::string, double>;
  Attributes() = default;
  Attributes(const Attributes& other) { *this = other; }
  Attributes& operator=(const Attributes& other) {
    if (this != &other)
      v_ = other.v_ ? std::make_unique<std::vector<value_type>>(*other.v_) : nullptr;
    return *this;
  }
  Attributes(Attributes&&) noexcept = default;
  Attributes& operator=(Attributes&&) noexcept = default;

  void emplace_back(std::string key, double value) {
    if (!v_) v_ = std::make_unique<std::vector<value_type>>();
    v_->emplace_back(std::move(key), value);
  }
  const value_type* begin() const { return v_ ? v_->data() : nullptr; }
  const value_type* end() const { return v_ ? v_->data() + v_->size() : nullptr; }
  size_t size() const { return v_ ? v_->size() : 0; }
  bool empty() const { return size() == 0; }
  friend bool operator==(const Attributes& a, const Attributes& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  std::unique_ptr<std::vector<value_type>> v_;
};

struct Bus {
  std::string id;
  double p_load = 0.0;  ///< pu, > 0 consumes
  double q_load = 0.0;  ///< pu
  double rating = 0.0;  ///< pu; > 0 can host a source
  long load_shape = -1;  ///< index into Network::load_shapes; −1: a constant load
  Attributes extra;
};

/// How a bus's load varies over the day or the year (an OpenDSS LoadShape): multipliers
/// of its p_load and q_load at sample times, repeating with a period. A scenario's
/// [[profile]] with load_shapes = true makes the loads follow them.
struct LoadShape {
  std::string name;
  std::vector<double> t;     ///< s from the start of the period, increasing
  std::vector<double> mult;  ///< one per sample
  double period = 0;         ///< s; 0: held after the last sample
};

struct Line {
  size_t from = 0;  ///< bus index
  size_t to = 0;    ///< bus index
  double r = 0.0;   ///< pu
  double x = 0.0;   ///< pu, > 0
  Attributes extra;
};

struct Network {
  std::string name;
  std::string source;  ///< file it was read from, for messages
  double base_mva = 1.0;
  double base_kv = 1.0;
  double frequency_hz = 60.0;
  std::vector<Bus> buses;
  std::vector<Line> lines;
  std::vector<LoadShape> load_shapes;
  IdIndex bus_index;

  /// Index of the bus with this id; throws Error naming the id and `context`.
  size_t BusIndex(const std::string& id, const std::string& context) const;
  /// "701–702": the line's end ids, for messages.
  std::string LineName(size_t line) const;
  double TotalLoad() const;
  double TotalRating() const;
};

/// Value of an attribute by name: the fixed keys (p_load, q_load, rating for buses;
/// r, x for lines) or an extra key. Returns false when absent.
bool FindAttribute(const Bus& bus, const std::string& key, double* value);
bool FindAttribute(const Line& line, const std::string& key, double* value);

/// Read a kron-network/1 file. Throws Error naming the file, the line (for syntax
/// errors) or the element and what is wrong.
Network ReadNetwork(const std::string& path);

/// What an importer simplified (warnings) and what it applied (notes), for the user.
struct ImportReport {
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

/// Read a MATPOWER case (format v2, .m): the file's statements after the data (unit
/// conversions) are evaluated as written; a statement outside the supported forms is
/// refused naming its line. Loads and impedances are per unit on baseMVA; generators in
/// service give their bus a rating of Pmax; out-of-service branches are left out.
Network ReadMatpower(const std::string& path, ImportReport* report = nullptr);

/// Read a GraphML network with Boost.Graph (attribute names in docs/formats.md). Throws
/// Error naming the file and the node or edge.
Network ReadGraphml(const std::string& path, ImportReport* report = nullptr);

/// Read an OpenDSS feeder (.dss, with its Redirect chain) as a balanced
/// positive-sequence network (the reduction is described in docs/formats.md).
Network ReadOpenDss(const std::string& path, ImportReport* report = nullptr);

/// Read a network in any supported format, by extension: .m (MATPOWER), .graphml, .dss
/// (OpenDSS), else kron-network/1 JSON.
Network ReadAnyNetwork(const std::string& path, ImportReport* report = nullptr);

/// The rules every network obeys, whatever it came from: at least one bus, positive
/// finite bases, unique non-empty bus ids (bus_index is rebuilt from them), finite
/// numbers, rating >= 0, lines between two different existing buses with x > 0 and
/// r >= 0. Throws Error naming net.source and the element. Every reader applies it,
/// and so does Study::Build to a network made in code.
void CheckNetwork(Network& net);

/// Write a kron-network/1 file (one bus or line per text line, 12 significant digits).
void WriteNetwork(const Network& net, const std::string& path);

/// Graph facts computed with Boost.Graph.
struct Topology {
  size_t n_islands = 0;
  std::vector<int> island;  ///< island of each bus, 0-based
  std::vector<size_t> island_size;
  bool radial = false;  ///< a forest: no cycle
  size_t n_cycles = 0;  ///< independent cycles: |E| − |V| + islands
  /// Breadth-first order of each island from its first bus; parent_line[root] = -1.
  std::vector<uint32_t> bfs_order;
  std::vector<int32_t> parent_line;
  size_t max_depth = 0;
  /// Depth-first preorder position of each bus (a subtree is a contiguous range):
  /// the engine lays out variables in this order for memory locality.
  std::vector<uint32_t> dfs_position;
};

/// `in_service` (one flag per line; empty: all) leaves switched-out lines out.
Topology AnalyzeTopology(const Network& net, const std::vector<uint8_t>& in_service = {});

/// Write the incidence matrix B (n × |E|, +1 at the from bus, −1 at the to bus) or
/// the weighted Laplacian L = B A Bᵀ with a_ij = E_i E_j / x_ij (E from bus key "E",
/// default 1) as a Matrix Market coordinate file.
void ExportIncidence(const Network& net, const std::string& path);
void ExportLaplacian(const Network& net, const std::string& path);

/// Line weights a_ij = E_i E_j / x_ij of the inductive model (E = bus key "E" or 1).
std::vector<double> LineWeights(const Network& net);

}  // namespace kron

#endif  // KRON_ENGINE_NETWORK_H_
