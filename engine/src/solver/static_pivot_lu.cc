#include "static_pivot_lu.h"

#include <amd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace kron::solver {

namespace {

constexpr int64_t kMax = std::numeric_limits<int32_t>::max();

// The filled graph of an elimination: R_k = later[first[k], first[k + 1]), k's neighbours
// left at its turn, as elimination positions, sorted.
struct Fill {
  std::vector<int32_t> first, later;
  int64_t updates = 0;  // Σ |R_k|²
};

// The symbolic factorization of A + Aᵀ in the order `position` gives each unknown: R_k is
// k's later neighbours and those its children in the elimination tree (the unknowns
// whose first remaining neighbour is k) have left. The entries of the `detached`
// unknowns' rows and columns are left out. False past `max_updates`.
bool Eliminate(const assembly::SparsePattern& pattern, const std::vector<int32_t>& position,
               const std::vector<uint8_t>& detached, int64_t max_updates, Fill& fill) {
  const int64_t n = pattern.n;
  // Each off-diagonal entry as a later neighbour of the earlier unknown (a counting
  // sort; an entry and its transpose both appear).
  std::vector<int32_t> adj_first(size_t(n) + 1, 0), adj(size_t(pattern.nnz()));
  auto for_each_entry = [&](auto&& f) {
    for (int64_t col = 0; col < n; ++col) {
      if (detached[size_t(col)]) continue;
      for (int64_t s = pattern.colptr[size_t(col)]; s < pattern.colptr[size_t(col) + 1]; ++s)
        if (const int32_t row = pattern.rowind[size_t(s)]; !detached[size_t(row)])
          f(position[size_t(row)], position[size_t(col)]);
    }
  };
  for_each_entry([&](int32_t r, int32_t c) {
    if (r != c) ++adj_first[size_t(std::min(r, c)) + 1];
  });
  for (int64_t k = 0; k < n; ++k) adj_first[size_t(k) + 1] += adj_first[size_t(k)];
  {
    std::vector<int32_t> cursor(adj_first.begin(), adj_first.end() - 1);
    for_each_entry([&](int32_t r, int32_t c) {
      if (r != c) adj[size_t(cursor[size_t(std::min(r, c))]++)] = std::max(r, c);
    });
  }
  std::vector<int32_t>& first = fill.first;
  std::vector<int32_t>& later = fill.later;
  first.assign(size_t(n) + 1, 0);
  later.clear();
  later.reserve(size_t(adj_first.back()));
  fill.updates = 0;
  std::vector<int32_t> mark(size_t(n), -1), child(size_t(n), -1), sibling(size_t(n), -1);
  for (int32_t k = 0; k < int32_t(n); ++k) {
    auto add = [&](int32_t j) {
      if (mark[size_t(j)] != k) mark[size_t(j)] = k, later.push_back(j);
    };
    for (int32_t e = adj_first[size_t(k)]; e < adj_first[size_t(k) + 1]; ++e) add(adj[size_t(e)]);
    for (int32_t c = child[size_t(k)]; c >= 0; c = sibling[size_t(c)])
      for (int32_t e = first[size_t(c)]; e < first[size_t(c) + 1]; ++e)
        if (later[size_t(e)] != k) add(later[size_t(e)]);
    const auto r0 = later.begin() + first[size_t(k)];
    std::sort(r0, later.end());
    const int64_t r = int64_t(later.end() - r0);
    fill.updates += r * r;
    if (fill.updates > max_updates || int64_t(later.size()) > (kMax - n) / 2) return false;
    first[size_t(k) + 1] = int32_t(later.size());
    if (r > 0) sibling[size_t(k)] = child[size_t(*r0)], child[size_t(*r0)] = k;
  }
  later.shrink_to_fit();
  return true;
}

// Another order of the same elimination tree, which fills exactly as `order` does: of the
// unknowns whose children are all eliminated, the one latest in memory goes first; the
// last `border` stay last, in their order. The variables are laid out bus by bus along
// the feeder, so this runs through them in reverse, as the tree elimination does, and
// keeps a solve's accesses near each other
// (in AMD's own order, at 10⁶ buses with a DAPI ring, a solve took 17–33 % and a
// factorization 5–10 % longer: kron_bench_kernels --dapi, alternating runs).
std::vector<int64_t> FollowLayout(const Fill& fill, const std::vector<int64_t>& order,
                                  size_t border) {
  const size_t n = order.size(), nt = n - border;
  std::vector<int32_t> waiting(n, 0);  // children not yet eliminated
  for (size_t k = 0; k < n; ++k)
    if (fill.first[k] < fill.first[k + 1]) ++waiting[size_t(fill.later[size_t(fill.first[k])])];
  std::vector<int32_t> position(n);  // of each variable in `order`
  for (size_t k = 0; k < n; ++k) position[size_t(order[k])] = int32_t(k);
  // The ready variables at or below `scan` are flagged, those above it (a parent laid out
  // after its child) queued; the scan only moves down, so the whole is linear but for them.
  std::vector<uint8_t> ready(n, 0);
  std::priority_queue<int64_t> above;
  int64_t scan = int64_t(n) - 1;
  auto make_ready = [&](size_t k) {
    const int64_t var = order[k];
    if (var > scan)
      above.push(var);
    else
      ready[size_t(var)] = 1;
  };
  for (size_t k = 0; k < nt; ++k)
    if (waiting[k] == 0) make_ready(k);
  std::vector<int64_t> out;
  out.reserve(n);
  while (out.size() < nt) {
    while (scan >= 0 && !ready[size_t(scan)]) --scan;
    int64_t var;
    if (!above.empty() && (scan < 0 || above.top() > scan)) {
      var = above.top();
      above.pop();
    } else {
      var = scan;
      ready[size_t(scan)] = 0;
    }
    out.push_back(var);
    const size_t k = size_t(position[size_t(var)]);
    if (fill.first[k] < fill.first[k + 1]) {
      const int32_t parent = fill.later[size_t(fill.first[k])];
      if (size_t(parent) < nt && --waiting[size_t(parent)] == 0) make_ready(size_t(parent));
    }
  }
  out.insert(out.end(), order.begin() + long(nt), order.end());
  return out;
}

// `fill` in another order of its elimination tree (FollowLayout's): the same sets R_k,
// their positions mapped old → new (`moved`) and each sorted again.
Fill Renumber(const Fill& fill, const std::vector<int32_t>& moved) {
  const size_t n = moved.size();
  std::vector<int32_t> was(n);  // new position → old
  for (size_t k = 0; k < n; ++k) was[size_t(moved[k])] = int32_t(k);
  Fill out;
  out.updates = fill.updates;
  out.first.assign(n + 1, 0);
  out.later.reserve(fill.later.size());
  for (size_t k = 0; k < n; ++k) {
    const size_t old = size_t(was[k]);
    for (int32_t e = fill.first[old]; e < fill.first[old + 1]; ++e)
      out.later.push_back(moved[size_t(fill.later[size_t(e)])]);
    std::sort(out.later.begin() + out.first[k], out.later.end());
    out.first[k + 1] = int32_t(out.later.size());
  }
  return out;
}

std::vector<int32_t> Positions(const std::vector<int64_t>& order) {
  std::vector<int32_t> position(order.size(), -1);
  for (size_t k = 0; k < order.size(); ++k) {
    const int64_t v = order[k];
    if (v < 0 || v >= int64_t(order.size()) || position[size_t(v)] >= 0)
      return {};  // not a permutation
    position[size_t(v)] = int32_t(k);
  }
  return position;
}

// KLU's default row scaling: each row's largest entry.
std::vector<double> RowScales(const assembly::SparsePattern& pattern, const double* values) {
  std::vector<double> scale(size_t(pattern.n), 0.0);
  for (int64_t s = 0; s < pattern.nnz(); ++s) {
    double& r = scale[size_t(pattern.rowind[size_t(s)])];
    r = std::max(r, std::abs(values[s]));
  }
  return scale;
}

}  // namespace

// The border, and of it the detached unknowns: those whose rows have entries in the
// border only (a synchronous frequency's reference row). Their columns, coupled to much
// of the matrix, are left out of the elimination's graph, where each would join the
// fill of every unknown it touches (at 10⁶ buses with DAPI, twice the updates): each
// enters the Schur complement by one pass down L, c̃ = L⁻¹ c, whose border entries are
// its column of S and whose others the solve subtracts, times the unknown's value, before
// its pass up U.
struct StaticPivotLu::Tail {
  std::vector<int32_t> var;   // the border's unknowns
  std::vector<int32_t> slot;  // S(i, j) at slot[i · b + j] of the factors; −1: no entry
  struct Entry {
    int32_t value, i, j;  // pattern entry `value` at S(i, j), or at row i of column j's c
  };
  std::vector<Entry> direct;  // a detached row's entries, into S
  std::vector<Entry> column;  // a detached column's others, into c (i: the row's unknown)
  std::vector<int32_t> detached;          // their border indices
  std::vector<std::vector<double>> spike;  // per detached unknown, then appended: L⁻¹ c
  Eigen::MatrixXd s;          // the Schur complement as the elimination leaves it
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  mutable Eigen::VectorXd y;
};

StaticPivotLu::~StaticPivotLu() = default;

std::unique_ptr<StaticPivotLu> StaticPivotLu::Plan(const assembly::SparsePattern& pattern,
                                                   const Elimination& elimination) {
  const int64_t n = pattern.n;
  if (n <= 0 || n >= kMax || pattern.nnz() >= kMax) return nullptr;
  std::vector<int64_t> order = elimination.order;
  const bool amd = order.empty();
  const size_t border = amd ? elimination.border_unknowns.size() : elimination.border;
  if (border > kMaxBorder || int64_t(border) > n) return nullptr;
  if (amd) {
    std::vector<int32_t> amd(static_cast<size_t>(n));
    const int status = amd_order(int32_t(n), pattern.colptr.data(), pattern.rowind.data(),
                                 amd.data(), nullptr, nullptr);
    if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) return nullptr;
    std::vector<uint8_t> in_border(size_t(n), 0);
    for (int64_t v : elimination.border_unknowns)
      if (v >= 0 && v < n) in_border[size_t(v)] = 1;
    for (int32_t v : amd)
      if (!in_border[size_t(v)]) order.push_back(v);
    order.insert(order.end(), elimination.border_unknowns.begin(),
                 elimination.border_unknowns.end());
  }
  if (int64_t(order.size()) != n) return nullptr;
  std::vector<int32_t> position = Positions(order);
  if (position.empty()) return nullptr;
  const int32_t nt = int32_t(n - int64_t(border));  // eliminated with static pivots
  // The detached: border unknowns whose rows have no entry outside the border.
  std::vector<uint8_t> detached(size_t(n), 0);
  for (size_t k = size_t(nt); k < size_t(n); ++k) detached[size_t(order[k])] = 1;
  for (int64_t col = 0; col < n; ++col)
    if (position[size_t(col)] < nt)
      for (int64_t s = pattern.colptr[size_t(col)]; s < pattern.colptr[size_t(col) + 1]; ++s)
        detached[size_t(pattern.rowind[size_t(s)])] = 0;
  Fill fill;
  if (!Eliminate(pattern, position, detached, kMaxUpdates * n, fill)) return nullptr;
  if (amd) {
    order = FollowLayout(fill, order, border);
    const std::vector<int32_t> old_position = std::move(position);
    position = Positions(order);
    std::vector<int32_t> moved(static_cast<size_t>(n));  // old position → new
    for (int64_t k = 0; k < n; ++k)
      moved[size_t(old_position[size_t(order[size_t(k)])])] = int32_t(k);
    fill = Renumber(fill, moved);
  }

  // The slots: 1/d_k at k, L(i, k) at n + e and U(k, i) at n + m + e for i = later[e].
  std::unique_ptr<StaticPivotLu> lu(new StaticPivotLu);
  lu->pattern_ = &pattern;
  lu->first_ = std::move(fill.first);
  lu->later_ = std::move(fill.later);
  const std::vector<int32_t>& first = lu->first_;
  std::vector<int32_t>& later = lu->later_;
  const int32_t m = int32_t(later.size());
  auto entry = [&](int32_t k, int32_t i) {  // the index e of i in R_k (R_k's end: none)
    const auto r0 = later.begin() + first[size_t(k)], r1 = later.begin() + first[size_t(k) + 1];
    const auto at = std::lower_bound(r0, r1, i);
    return int32_t((at != r1 && *at == i ? at : r1) - later.begin());
  };
  auto slot = [&](int32_t row, int32_t col) {
    if (row == col) return row;
    return row > col ? int32_t(n) + entry(col, row) : int32_t(n) + m + entry(row, col);
  };
  if (border > 0) {
    lu->border_ = std::make_unique<Tail>();
    Tail& b = *lu->border_;
    b.var.assign(order.end() - long(border), order.end());
    b.slot.assign(border * border, -1);
    for (int32_t i = 0; i < int32_t(border); ++i) {
      if (detached[size_t(b.var[size_t(i)])]) b.detached.push_back(i);
      for (int32_t j = 0; j < int32_t(border); ++j) {
        const int32_t row = nt + i, col = nt + j, k = std::min(row, col);
        if (row == col || entry(k, std::max(row, col)) < first[size_t(k) + 1])
          b.slot[size_t(i) * border + size_t(j)] = slot(row, col);
      }
    }
    b.spike.resize(b.detached.size());
    b.s.resize(long(border), long(border));
    b.y.resize(long(border));
  }
  // Each pattern entry's slot; a detached unknown's entries go to the border's lists,
  // and their slot is the last, which nothing reads.
  lu->value_.resize(size_t(pattern.nnz()));
  for (int64_t col = 0; col < n; ++col)
    for (int64_t s = pattern.colptr[size_t(col)]; s < pattern.colptr[size_t(col) + 1]; ++s) {
      const int32_t row = pattern.rowind[size_t(s)];
      const int32_t pr = position[size_t(row)], pc = position[size_t(col)];
      if (!detached[size_t(row)] && !detached[size_t(col)]) {
        lu->value_[size_t(s)] = slot(pr, pc);
        continue;
      }
      Tail& b = *lu->border_;
      lu->value_[size_t(s)] = int32_t(n) + 2 * m;
      if (detached[size_t(row)]) {
        b.direct.push_back({int32_t(s), pr - nt, pc - nt});
      } else {
        const int32_t d = int32_t(std::find(b.detached.begin(), b.detached.end(), pc - nt) -
                                  b.detached.begin());
        b.column.push_back({int32_t(s), row, d});
      }
    }
  int64_t updates = 0;
  for (int32_t k = 0; k < nt; ++k) updates += int64_t(first[size_t(k) + 1] - first[size_t(k)]) *
                                              (first[size_t(k) + 1] - first[size_t(k)]);
  lu->update_.reserve(size_t(updates));
  for (int32_t k = 0; k < nt; ++k)
    for (int32_t a = first[size_t(k)]; a < first[size_t(k) + 1]; ++a)
      for (int32_t b = first[size_t(k)]; b < first[size_t(k) + 1]; ++b)
        lu->update_.push_back(slot(later[size_t(a)], later[size_t(b)]));
  lu->var_.resize(size_t(n));
  for (int64_t k = 0; k < n; ++k) lu->var_[size_t(k)] = int32_t(order[size_t(k)]);
  for (int32_t& i : later) i = lu->var_[size_t(i)];  // the solve works on the unknowns
  return lu;
}

void StaticPivotLu::Release() {
  std::vector<double>().swap(factor_);
  if (border_)
    for (std::vector<double>& c : border_->spike) std::vector<double>().swap(c);
}

void StaticPivotLu::ReleaseAppended() {
  if (!border_) return;
  border_->spike.resize(border_->detached.size());
  border_->spike.shrink_to_fit();
  appended_ = 0;
}

bool StaticPivotLu::Factor(const double* values, double threshold) {
  return FactorWith(values, threshold, nullptr);
}

bool StaticPivotLu::Factor(const double* values, double threshold, const Appended& appended) {
  return FactorWith(values, threshold, &appended);
}

std::vector<int64_t> StaticPivotLu::Border() const {
  if (!border_) return {};
  return {border_->var.begin(), border_->var.end()};
}

bool StaticPivotLu::FactorWith(const double* values, double threshold, const Appended* appended) {
  const size_t n = var_.size(), m = later_.size(), nt = n - (border_ ? border_->var.size() : 0);
  appended_ = appended ? appended->count : 0;
  for (size_t r = 0; appended && r < appended->rows.size(); ++r) {  // the border's, or theirs
    const Appended::Entry& e = appended->rows[r];
    if (e.row >= appended_ || e.col < 0 || e.col >= int64_t(n + appended_)) return false;
    if (e.col < int64_t(n) &&
        (!border_ || std::find(border_->var.begin(), border_->var.end(), int32_t(e.col)) ==
                         border_->var.end()))
      return false;
  }
  factor_.assign(n + 2 * m + 1, 0.0);  // the last: the detached entries' (Plan)
  for (size_t s = 0; s < value_.size(); ++s) factor_[size_t(value_[s])] = values[s];
  double* const f = factor_.data();
  double* const inv_d = f;  // holds the pivot d_k while it accumulates, then 1 / d_k
  double* const l = f + n;
  const double* const u = f + n + m;
  const int32_t* update = update_.data();
  std::vector<double> row_scale;  // KLU's, at the first pivot the unscaled test refuses
  for (size_t k = 0; k < nt; ++k) {
    const int32_t e0 = first_[k], e1 = first_[k + 1];
    const double d = inv_d[k];
    if (!std::isfinite(d) || d == 0.0) return false;
    double below = 0.0;  // the largest entry below the pivot
    for (int32_t e = e0; e < e1; ++e) below = std::max(below, std::abs(l[e]));
    if (!(std::abs(d) >= threshold * below)) {  // then as KLU tests it, on the scaled rows
      if (row_scale.empty()) row_scale = RowScales(*pattern_, values);
      double scaled = 0.0;
      for (int32_t e = e0; e < e1; ++e)
        if (const double r = row_scale[size_t(later_[size_t(e)])]; r > 0)
          scaled = std::max(scaled, std::abs(l[e]) / r);
      if (!(std::abs(d) >= threshold * scaled * row_scale[size_t(var_[k])])) return false;
    }
    inv_d[k] = 1.0 / d;
    for (int32_t e = e0; e < e1; ++e) l[e] *= inv_d[k];
    for (int32_t a = e0; a < e1; ++a)
      for (int32_t b = e0; b < e1; ++b) f[*update++] -= l[a] * u[b];
  }
  if (!border_) return appended_ == 0;
  Tail& b = *border_;
  const size_t nb = b.var.size(), nd = b.detached.size(), ns = nb + appended_;
  b.s.setZero(long(ns), long(ns));
  b.y.resize(long(ns));
  for (size_t i = 0; i < nb; ++i)
    for (size_t j = 0; j < nb; ++j)
      if (const int32_t at = b.slot[i * nb + j]; at >= 0) b.s(long(i), long(j)) = f[at];
  // c̃ = L⁻¹ c for each detached and appended unknown: its border entries into S.
  b.spike.resize(nd + appended_);
  for (size_t q = 0; q < nd + appended_; ++q) {
    std::vector<double>& c = b.spike[q];
    if (q < nd) {
      c.assign(n, 0.0);
      for (const Tail::Entry& e : b.column)
        if (size_t(e.j) == q) c[size_t(e.i)] += values[e.value];
    } else {
      const double* column = appended->columns + (q - nd) * n;
      c.assign(column, column + n);
    }
    DownL(c.data());
    const long col = q < nd ? long(b.detached[q]) : long(nb + q - nd);
    for (size_t i = 0; i < nb; ++i) {
      double& border_entry = c[size_t(b.var[i])];  // then zero: the solve reads the rest
      b.s(long(i), col) += border_entry;
      border_entry = 0.0;
    }
  }
  for (const Tail::Entry& e : b.direct) b.s(e.i, e.j) += values[e.value];
  for (size_t r = 0; appended && r < appended->rows.size(); ++r) {  // checked above
    const Appended::Entry& e = appended->rows[r];
    const long col = e.col >= int64_t(n)
                         ? long(nb) + long(e.col - int64_t(n))
                         : long(std::find(b.var.begin(), b.var.end(), int32_t(e.col)) -
                                b.var.begin());
    b.s(long(nb + e.row), col) += e.value;
  }
  b.lu.compute(b.s);
  const Eigen::VectorXd diag = b.lu.matrixLU().diagonal();
  return diag.allFinite() && (diag.array() != 0.0).all();
}

void StaticPivotLu::DownL(double* b) const {
  const size_t n = var_.size(), nt = n - (border_ ? border_->var.size() : 0);
  const double* const l = factor_.data() + n;
  for (size_t k = 0; k < nt; ++k) {
    const double y = b[var_[k]];
    for (int32_t e = first_[k]; e < first_[k + 1]; ++e) b[later_[size_t(e)]] -= l[e] * y;
  }
}

bool StaticPivotLu::Solve(double* b, bool negated) const {
  return negated ? SolveAs<true>(b) : SolveAs<false>(b);
}

// With kNegated, the border's values and the pass up U are written negated, and read so:
// −(A⁻¹ b), the same values as A⁻¹ (−b) (negation is exact). Each value of the answer
// enters `finite` as v − v: 0 unless v is NaN or infinite.
template <bool kNegated>
bool StaticPivotLu::SolveAs(double* b) const {
  auto as_written = [](double v) { return kNegated ? -v : v; };
  double finite = 0.0;
  const size_t n = var_.size(), m = later_.size(), nt = n - (border_ ? border_->var.size() : 0);
  const double* const inv_d = factor_.data();
  const double* const l = inv_d + n;
  const double* const u = l + m;
  DownL(b);
  if (border_) {  // S x_B = y_B, then the detached columns out of the rest: y −= c̃ x_d
    const Tail& t = *border_;
    const size_t nb = t.var.size(), nd = t.detached.size();
    Eigen::VectorXd& y = t.y;
    for (size_t i = 0; i < nb; ++i) y[long(i)] = b[t.var[i]];
    for (size_t j = 0; j < appended_; ++j) y[long(nb + j)] = b[n + j];
    y = t.lu.solve(y);
    for (size_t q = 0; q < nd + appended_; ++q) {  // the border's own entries of c̃ are 0
      const double x = y[q < nd ? long(t.detached[q]) : long(nb + q - nd)];
      const double* c = t.spike[q].data();
      for (size_t v = 0; v < n; ++v) b[v] -= c[v] * x;
    }
    for (size_t i = 0; i < nb; ++i) b[t.var[i]] = as_written(y[long(i)]);
    for (size_t j = 0; j < appended_; ++j) b[n + j] = as_written(y[long(nb + j)]);
    finite += (y.array() - y.array()).sum();
  }
  for (size_t k = nt; k-- > 0;) {  // U x = y
    double x = b[var_[k]];
    for (int32_t e = first_[k]; e < first_[k + 1]; ++e)
      x -= u[e] * as_written(b[later_[size_t(e)]]);
    x *= inv_d[k];
    finite += x - x;
    b[var_[k]] = as_written(x);
  }
  return finite == 0.0;
}

}  // namespace kron::solver
