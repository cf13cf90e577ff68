// IdIndex over Abseil's flat hash set: the set holds bus numbers, hashed and compared
// through the packed ids they name (heterogeneous lookup by string_view), so that no id
// is a node of its own and the table stays valid however the network is copied. Ids
// that number the buses in order (base, base + 1, ..., as decimal whole numbers: every
// generated feeder, many test cases) are held as their count alone, neither text nor
// table: an id is found from its number, until the first id that breaks the sequence
// spells out those before it and builds their table.
#include <absl/container/flat_hash_set.h>
#include <absl/hash/hash.h>

#include <limits>
#include <string>

#include "kron/engine/error.h"
#include "kron/engine/network.h"

namespace kron {
namespace {

// The id as a decimal whole number without leading zeros (its only spelling), or −1.
int64_t Number(std::string_view id) {
  if (id.empty() || id.size() > 18 || (id[0] == '0' && id.size() > 1)) return -1;
  int64_t v = 0;
  for (const char ch : id) {
    if (ch < '0' || ch > '9') return -1;
    v = 10 * v + (ch - '0');
  }
  return v;
}

}  // namespace

struct IdIndex::Impl {
  // While the ids count up from base, nothing but their count is held. Else bus k's id is
  // ids[start[k], start[k + 1]) and the table holds the numbers k. Small slots keep the
  // table and the ids (20 bytes per bus in all) in the caches as long as they can be: at
  // 10⁶ buses every lookup of a line's end is a random one.
  size_t n = 0;
  int64_t base = -1;  // while the ids are base, base + 1, ...: the first's number; else −1
  std::string ids;
  std::vector<uint32_t> start{0};
  size_t reserve = 0;  // the table's size when it is built

  size_t size() const { return n; }
  std::string_view Id(uint32_t k) const { return {ids.data() + start[k], start[k + 1] - start[k]}; }
  struct Hash {
    using is_transparent = void;
    const Impl* m;
    size_t operator()(std::string_view id) const { return absl::Hash<std::string_view>{}(id); }
    size_t operator()(uint32_t k) const { return (*this)(m->Id(k)); }
  };
  struct Eq {
    using is_transparent = void;
    const Impl* m;
    bool operator()(uint32_t a, uint32_t b) const { return m->Id(a) == m->Id(b); }
    bool operator()(uint32_t a, std::string_view b) const { return m->Id(a) == b; }
    bool operator()(std::string_view a, uint32_t b) const { return a == m->Id(b); }
  };
  absl::flat_hash_set<uint32_t, Hash, Eq> set{0, Hash{this}, Eq{this}};

  void Append(std::string_view id) {
    ids.append(id);
    start.push_back(uint32_t(ids.size()));
  }
  // The ids so far spelled out and their table: the sequence has ended.
  void BuildSet() {
    start.reserve(std::max(reserve, n) + 1);
    if (base >= 0)
      for (size_t k = 0; k < n; ++k) Append(std::to_string(base + int64_t(k)));
    base = -1;
    set.reserve(std::max(reserve, n));
    for (uint32_t k = 0; k < n; ++k) set.insert(k);
  }

  Impl() = default;
  Impl(const Impl& o) : n(o.n), base(o.base), ids(o.ids), start(o.start) {
    if (base < 0) BuildSet();
  }
};

IdIndex::IdIndex() = default;
IdIndex::~IdIndex() = default;
IdIndex::IdIndex(const IdIndex& other)
    : impl_(other.impl_ ? std::make_unique<Impl>(*other.impl_) : nullptr) {}
IdIndex& IdIndex::operator=(const IdIndex& other) {
  if (this != &other) impl_ = other.impl_ ? std::make_unique<Impl>(*other.impl_) : nullptr;
  return *this;
}
IdIndex::IdIndex(IdIndex&&) noexcept = default;
IdIndex& IdIndex::operator=(IdIndex&&) noexcept = default;

size_t IdIndex::Find(std::string_view id) const {
  if (!impl_) return npos;
  const Impl& m = *impl_;
  if (m.base >= 0) {
    const int64_t v = Number(id);
    return v >= m.base && size_t(v - m.base) < m.size() ? size_t(v - m.base) : npos;
  }
  const auto it = m.set.find(id);
  return it == m.set.end() ? npos : *it;
}

size_t IdIndex::Find(std::string_view id, size_t hint) const {
  if (impl_ && impl_->base >= 0) return Find(id);
  return hint < size() && impl_->Id(uint32_t(hint)) == id ? hint : Find(id);
}

std::pair<size_t, bool> IdIndex::Insert(std::string_view id) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  Impl& m = *impl_;
  const size_t k = m.size();
  if (k >= std::numeric_limits<uint32_t>::max()) throw Error("more than 2^32 - 1 bus ids");
  if (k == 0 && m.set.empty()) {
    m.base = Number(id);
    if (m.base < 0) m.BuildSet();  // no sequence: the table from the start, as reserved
  }
  if (m.base >= 0) {
    if (Number(id) == m.base + int64_t(k)) return ++m.n, std::pair{k, true};
    m.BuildSet();  // the sequence ends here
  }
  if (m.ids.size() + id.size() > std::numeric_limits<uint32_t>::max())
    throw Error("the bus ids take more than 2^32 - 1 characters");
  m.Append(id);  // first: the new number is hashed through it
  const auto [it, added] = m.set.insert(uint32_t(k));
  if (added)
    ++m.n;
  else
    m.start.pop_back(), m.ids.resize(m.start.back());
  return {*it, added};
}

void IdIndex::Prefetch(std::string_view id) const {
  if (impl_ && impl_->base < 0) impl_->set.prefetch(id);
}

void IdIndex::Reserve(size_t n) {
  if (!impl_) impl_ = std::make_unique<Impl>();
  impl_->reserve = n;
  if (impl_->base >= 0 || impl_->size() == 0) return;  // the table is built when needed
  impl_->set.reserve(n);
  impl_->start.reserve(n + 1);
}

void IdIndex::Clear() { impl_.reset(); }

size_t IdIndex::size() const { return impl_ ? impl_->size() : 0; }

std::string IdIndex::Id(size_t k) const {
  const Impl& m = *impl_;
  return m.base >= 0 ? std::to_string(m.base + int64_t(k)) : std::string(m.Id(uint32_t(k)));
}

}  // namespace kron
