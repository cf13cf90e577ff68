#include "tree_elimination.h"

#include <Eigen/Dense>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

namespace kron::solver {

struct TreeElimination::Border {
  struct Entry {
    int32_t row, col, slot;  // border indices and the slot of a(B_row, B_col)
  };
  std::vector<int32_t> var;  // the unknown of each border index
  std::vector<Entry> block;
  Eigen::MatrixXd s;  // the Schur complement as the elimination leaves it
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  mutable Eigen::VectorXd y;
};

TreeElimination::~TreeElimination() = default;

namespace {

// Another order of the same forest (parent[k]: k's parent's position, or −1) that sums as
// this one does: each unknown after its children, and each parent's children in the order
// they have here, so that every pivot and every value of a solve is the same sum, term by
// term. A feeder's unknowns come mostly in chains, each the parent of the one before, and
// a pass of the solve along a chain waits at every unknown for the one before (a store,
// then its load: 9.1 ms for a 10⁶-unknown chain against 2.7 for four chains interleaved,
// on this machine). So `fronts` stretches of the order, each contiguous, are taken one
// unknown at a time in turn: each front takes its next unknown that is ready, in order, or
// the first of those it passed before they were.
std::vector<int32_t> Interleaved(const std::vector<int32_t>& parent, int fronts) {
  const int32_t n = int32_t(parent.size());
  std::vector<int32_t> pending(size_t(n), 0);     // children not yet taken
  std::vector<int32_t> next_sibling(size_t(n), -1), last_child(size_t(n), -1);
  std::vector<uint8_t> after_sibling(size_t(n), 0);  // its sibling before it not yet taken
  for (int32_t k = 0; k < n; ++k) {
    const int32_t p = parent[size_t(k)];
    if (p < 0) continue;
    ++pending[size_t(p)];
    if (last_child[size_t(p)] >= 0)
      next_sibling[size_t(last_child[size_t(p)])] = k, after_sibling[size_t(k)] = 1;
    last_child[size_t(p)] = k;
  }
  struct Front {
    int32_t lo = 0, hi = 0, scan = 0;
    std::priority_queue<int32_t, std::vector<int32_t>, std::greater<>> passed;  // ready since
  };
  std::vector<Front> front(static_cast<size_t>(fronts));
  std::vector<uint8_t> front_of(static_cast<size_t>(n));
  for (int f = 0; f < fronts; ++f) {
    Front& fr = front[size_t(f)];
    fr.lo = fr.scan = int32_t(int64_t(n) * f / fronts);
    fr.hi = int32_t(int64_t(n) * (f + 1) / fronts);
    std::fill(front_of.begin() + fr.lo, front_of.begin() + fr.hi, uint8_t(f));
  }
  std::vector<uint8_t> ready(size_t(n), 0);  // at or beyond its front's scan
  auto make_ready = [&](int32_t k) {
    Front& f = front[front_of[size_t(k)]];
    if (k < f.scan)
      f.passed.push(k);
    else
      ready[size_t(k)] = 1;
  };
  for (int32_t k = 0; k < n; ++k)
    if (pending[size_t(k)] == 0 && !after_sibling[size_t(k)]) make_ready(k);
  std::vector<int32_t> out;
  out.reserve(size_t(n));
  for (int idle = 0, turn = 0; out.size() < size_t(n); turn = (turn + 1) % fronts) {
    // Some unknown is always ready (the first of this order not taken): a full round with
    // none would be a defect here, and the order as it was is as good.
    if (idle == fronts) {
      out.resize(size_t(n));
      std::iota(out.begin(), out.end(), 0);
      return out;
    }
    Front& f = front[size_t(turn)];
    while (f.scan < f.hi && !ready[size_t(f.scan)]) ++f.scan;
    int32_t k;
    if (!f.passed.empty() && (f.scan >= f.hi || f.passed.top() < f.scan)) {
      k = f.passed.top();
      f.passed.pop();
    } else if (f.scan < f.hi) {
      k = f.scan++;
    } else {
      ++idle;  // nothing of this front is ready now
      continue;
    }
    idle = 0;
    out.push_back(k);
    if (const int32_t p = parent[size_t(k)];
        p >= 0 && --pending[size_t(p)] == 0 && !after_sibling[size_t(p)])
      make_ready(p);
    if (const int32_t s = next_sibling[size_t(k)]; s >= 0) {
      after_sibling[size_t(s)] = 0;
      if (pending[size_t(s)] == 0) make_ready(s);
    }
  }
  return out;
}

}  // namespace

std::unique_ptr<TreeElimination> TreeElimination::Plan(const assembly::SparsePattern& pattern,
                                                       const std::vector<int64_t>& order,
                                                       size_t border) {
  std::unique_ptr<TreeElimination> t = PlanInOrder(pattern, order, border);
  if (!t || border > 0) return t;  // a border sums all its entries in one order: kept
  std::vector<int32_t> parent(t->slots_.size());
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = t->slots_[k].parent;
  const std::vector<int32_t> taken = Interleaved(parent, kFronts);
  std::vector<int64_t> interleaved(order.size());
  for (size_t k = 0; k < taken.size(); ++k) interleaved[k] = order[size_t(taken[k])];
  return PlanInOrder(pattern, interleaved, border);
}

std::unique_ptr<TreeElimination> TreeElimination::PlanInOrder(
    const assembly::SparsePattern& pattern, const std::vector<int64_t>& order, size_t border) {
  const int64_t n = pattern.n;
  constexpr int64_t kMax = std::numeric_limits<int32_t>::max();
  if (order.empty() || int64_t(order.size()) != n || n >= kMax || pattern.nnz() >= kMax ||
      border > kMaxBorder || int64_t(border) > n)
    return nullptr;
  const int32_t nt = int32_t(n - int64_t(border));  // the tree unknowns come first
  std::vector<int32_t> position(size_t(n), -1);
  for (int64_t k = 0; k < n; ++k) {
    const int64_t v = order[size_t(k)];
    if (v < 0 || v >= n || position[size_t(v)] >= 0) return nullptr;  // not a permutation
    position[size_t(v)] = int32_t(k);
  }
  std::unique_ptr<TreeElimination> t(new TreeElimination);
  t->slots_.resize(size_t(nt));
  std::vector<uint64_t> mask(border ? size_t(nt) : 0);  // border indices per tree unknown
  struct Direct {
    int32_t tree, index, slot;
    bool lower;
  };
  std::vector<Direct> direct;  // entries between a tree unknown and a border one
  if (border) {
    t->border_ = std::make_unique<Border>();
    t->border_->var.assign(order.end() - long(border), order.end());
  }
  for (int64_t col = 0; col < n; ++col) {
    const int32_t jc = position[size_t(col)];
    for (int64_t s = pattern.colptr[size_t(col)]; s < pattern.colptr[size_t(col) + 1]; ++s) {
      const int32_t jr = position[size_t(pattern.rowind[size_t(s)])];
      const int32_t first = std::min(jr, jc), later = std::max(jr, jc);
      if (first >= nt) {  // in the border block
        t->border_->block.push_back({jr - nt, jc - nt, int32_t(s)});
      } else if (jr == jc) {
        t->slots_[size_t(jc)].diag = int32_t(s);
      } else if (later >= nt) {  // a tree unknown's entry in a border row or column
        mask[size_t(first)] |= uint64_t(1) << (later - nt);
        direct.push_back({first, later - nt, int32_t(s), first == jc});
      } else {
        // The entry couples the earlier of two tree unknowns to the later: its parent.
        Slots& f = t->slots_[size_t(first)];
        if (f.parent >= 0 && f.parent != later) return nullptr;  // a second neighbour left
        f.parent = later;
        (first == jc ? f.lower : f.upper) = int32_t(s);  // a_pj below, a_jp above
      }
    }
  }
  Pivots& p = t->pivots_;  // a border unknown's pivot is in the dense LU
  p.var.resize(size_t(nt));
  p.parent_var.resize(size_t(nt));
  t->factor_nonzeros_ = 2 * n;
  for (int32_t k = 0; k < nt; ++k) {
    p.var[size_t(k)] = int32_t(order[size_t(k)]);
    const Slots& s = t->slots_[size_t(k)];
    p.parent_var[size_t(k)] = s.parent >= 0 ? int32_t(order[size_t(s.parent)]) : -1;
    t->factor_nonzeros_ += (s.lower >= 0) + (s.upper >= 0);
  }
  if (!border) return t;

  // The fill: a tree unknown's border entries are those of its whole subtree.
  for (int32_t k = 0; k < nt; ++k)
    if (t->slots_[size_t(k)].parent >= 0)
      mask[size_t(t->slots_[size_t(k)].parent)] |= mask[size_t(k)];
  t->first_.assign(size_t(nt) + 1, 0);
  for (int32_t k = 0; k < nt; ++k)
    t->first_[size_t(k) + 1] = t->first_[size_t(k)] + std::popcount(mask[size_t(k)]);
  t->entries_.resize(size_t(t->first_[size_t(nt)]));
  auto entry_of = [&](int32_t k, int index) {
    const uint64_t below = mask[size_t(k)] & ((uint64_t(1) << index) - 1);
    return t->first_[size_t(k)] + std::popcount(below);
  };
  for (int32_t k = 0; k < nt; ++k) {
    const int32_t parent = t->slots_[size_t(k)].parent;
    for (uint64_t m = mask[size_t(k)]; m; m &= m - 1) {
      const int index = std::countr_zero(m);
      BorderEntry& e = t->entries_[size_t(entry_of(k, index))];
      e.index = uint8_t(index);
      if (parent >= 0) e.in_parent = entry_of(parent, index);
    }
  }
  for (const Direct& d : direct)
    (d.lower ? t->entries_[size_t(entry_of(d.tree, d.index))].lower
             : t->entries_[size_t(entry_of(d.tree, d.index))].upper) = d.slot;
  const long b = long(border);
  t->factor_nonzeros_ += 2 * long(t->entries_.size()) + b * b - b;
  t->border_->s.resize(b, b);
  t->border_->y.resize(b);
  return t;
}

std::vector<int64_t> TreeElimination::Order() const {
  std::vector<int64_t> order(pivots_.var.begin(), pivots_.var.end());
  if (border_) order.insert(order.end(), border_->var.begin(), border_->var.end());
  return order;
}

void TreeElimination::Release() {
  Pivots& p = pivots_;
  for (std::vector<double>* v : {&p.l, &p.u, &p.inv_d, &p.border_l, &p.border_u})
    std::vector<double>().swap(*v);
}

bool TreeElimination::Factor(const double* values, double threshold) {
  const size_t nt = slots_.size();
  Pivots& p = pivots_;
  for (std::vector<double>* v : {&p.l, &p.u, &p.inv_d}) v->resize(nt);
  auto value = [&](int32_t slot) { return slot >= 0 ? values[slot] : 0.0; };
  // inv_d holds the pivot d_j while it accumulates, then 1 / d_j.
  double* const l = p.l.data();
  double* const u = p.u.data();
  double* const inv_d = p.inv_d.data();
  for (size_t k = 0; k < nt; ++k) inv_d[k] = value(slots_[k].diag);
  double* bl = nullptr;  // L(B_i, j) and U(j, B_i) per border entry
  double* bu = nullptr;
  if (border_) {
    p.border_l.resize(entries_.size()), p.border_u.resize(entries_.size());
    bl = p.border_l.data(), bu = p.border_u.data();
    for (size_t e = 0; e < entries_.size(); ++e)
      bl[e] = value(entries_[e].lower), bu[e] = value(entries_[e].upper);
    border_->s.setZero();
    for (const Border::Entry& e : border_->block) border_->s(e.row, e.col) += values[e.slot];
  }
  for (size_t k = 0; k < nt; ++k) {
    const Slots& s = slots_[k];
    const double d = inv_d[k];
    if (!std::isfinite(d) || d == 0.0) return false;
    const double a_pj = value(s.lower), a_jp = value(s.upper);
    double below = std::abs(a_pj);  // the largest entry below the pivot
    const int32_t e0 = border_ ? first_[k] : 0, e1 = border_ ? first_[k + 1] : 0;
    for (int32_t e = e0; e != e1; ++e) below = std::max(below, std::abs(bl[e]));
    if (!(std::abs(d) >= threshold * below)) return false;  // KLU would exchange rows
    l[k] = a_pj / d;
    u[k] = a_jp;
    inv_d[k] = 1.0 / d;
    for (int32_t e = e0; e != e1; ++e) bl[e] *= inv_d[k];
    if (s.parent >= 0) {
      inv_d[size_t(s.parent)] -= l[k] * a_jp;
      for (int32_t e = e0; e != e1; ++e) {
        const int32_t q = entries_[size_t(e)].in_parent;
        bl[q] -= bl[e] * a_jp;  // a(B_i, p) −= L(B_i, j) U(j, p)
        bu[q] -= l[k] * bu[e];  // a(p, B_i) −= L(p, j) U(j, B_i)
      }
    }
    for (int32_t e = e0; e != e1; ++e)
      for (int32_t f = e0; f != e1; ++f)
        border_->s(entries_[size_t(e)].index, entries_[size_t(f)].index) -= bl[e] * bu[f];
  }
  if (!border_) return true;
  border_->lu.compute(border_->s);
  const Eigen::VectorXd diag = border_->lu.matrixLU().diagonal();
  return diag.allFinite() && (diag.array() != 0.0).all();
}

bool TreeElimination::Solve(double* b, bool negated) const {
  return negated ? SolveAs<true>(b) : SolveAs<false>(b);
}

// With kNegated, the pass up U writes each value negated and reads those it wrote
// negated again: −(A⁻¹ b), the same values as A⁻¹ (−b) (negation is exact). Each value
// of the answer enters `finite` as v − v: 0 unless v is NaN or infinite.
template <bool kNegated>
bool TreeElimination::SolveAs(double* b) const {
  auto as_written = [](double v) { return kNegated ? -v : v; };
  double finite = 0.0;
  const size_t nt = slots_.size();
  const double* const l = pivots_.l.data();
  const double* const u = pivots_.u.data();
  const double* const inv_d = pivots_.inv_d.data();
  const int32_t* const var = pivots_.var.data();
  const int32_t* const parent = pivots_.parent_var.data();
  for (size_t k = 0; k < nt; ++k) {  // L y = b, leaves to roots, then into the border
    const double y = b[var[k]];
    if (parent[k] >= 0) b[parent[k]] -= l[k] * y;
    if (border_)
      for (int32_t e = first_[k]; e < first_[k + 1]; ++e)
        b[border_->var[entries_[size_t(e)].index]] -= pivots_.border_l[size_t(e)] * y;
  }
  if (border_) {
    Eigen::VectorXd& y = border_->y;
    for (size_t i = 0; i < border_->var.size(); ++i) y[long(i)] = b[border_->var[i]];
    y = border_->lu.solve(y);
    for (size_t i = 0; i < border_->var.size(); ++i) b[border_->var[i]] = as_written(y[long(i)]);
    finite += (y.array() - y.array()).sum();
  }
  for (size_t k = nt; k-- > 0;) {  // U x = y, roots to leaves
    double x = b[var[k]];
    if (parent[k] >= 0) x -= u[k] * as_written(b[parent[k]]);
    if (border_)
      for (int32_t e = first_[k]; e < first_[k + 1]; ++e)
        x -= pivots_.border_u[size_t(e)] *
             as_written(b[border_->var[entries_[size_t(e)].index]]);
    x *= inv_d[k];
    finite += x - x;
    b[var[k]] = as_written(x);
  }
  return finite == 0.0;
}

}  // namespace kron::solver
