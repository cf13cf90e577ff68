#include "fast_vector_ops.h"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

namespace kron::solver {
namespace {

// The entries of a chunk: every pending operation runs over one chunk before the next,
// so that the vectors a run of operations shares stay in the cache between them.
constexpr sunindextype kChunk = 512;  // a multiple of 4 (the norm's partial sums)
constexpr int kMaxTerms = 8;          // a linear combination's vectors in one operation
constexpr int kMaxPending = 32;

// One elementwise operation, z_i = f(x_i, y_i, ...), waiting for its vectors' values to
// be asked for.
struct Op {
  // kAxpbyConstX, kAxpbyConstY: kAxpby with every entry of x, or of y, c[0].
  enum class Kind : uint8_t { kAxpby, kAxpbyConstX, kAxpbyConstY, kScale, kConst, kCombination,
                              kCaller };
  Kind kind = Kind::kConst;
  int terms = 0;  // kCombination: c[0..terms) and x[0..terms)
  double a = 0, b = 0;
  const double* x[kMaxTerms] = {};
  double c[kMaxTerms] = {};
  const double* y = nullptr;  // kCaller: the vector it reads, at any entry
  double* z = nullptr;
  ChunkKernel kernel = nullptr;  // kCaller
  const void* data = nullptr;
};

// A weighted sum of squares, Σ (x_i w_i)² over the entries with m_i > 0 (all when m is
// null), in four partial sums over the entries i ≡ 0, 1, 2, 3 (mod 4), the last n mod 4
// entries into the first.
struct SquareSum {
  const double* x = nullptr;
  const double* w = nullptr;
  const double* m = nullptr;
  const uint8_t* on = nullptr;  // m_i > 0, where the mask is held compact
  double s[4] = {0, 0, 0, 0};
  // Over entries [i0, i1), i0 a multiple of 4; in locals, as Apply's loops.
  void Add(sunindextype i0, sunindextype i1) {
    if (on != nullptr)
      AddMasked(i0, i1, [on = on](sunindextype k) { return on[k] != 0; });
    else if (m != nullptr)
      AddMasked(i0, i1, [m = m](sunindextype k) { return m[k] > 0; });
    else
      AddMasked(i0, i1, [](sunindextype) { return true; });
  }
  template <class In>
  void AddMasked(sunindextype i0, sunindextype i1, In in) {
    const double* const xv = x;
    const double* const wv = w;
    auto term = [&](sunindextype k) {
      const double p = xv[k] * wv[k];
      return in(k) ? p * p : 0.0;
    };
    double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
    sunindextype i = i0;
    for (; i + 4 <= i1; i += 4) {
      s0 += term(i);
      s1 += term(i + 1);
      s2 += term(i + 2);
      s3 += term(i + 3);
    }
    for (; i < i1; ++i) s0 += term(i);
    s[0] = s0, s[1] = s1, s[2] = s2, s[3] = s3;
  }
  double Total() const { return (s[0] + s[1]) + (s[2] + s[3]); }
};

// The operations enqueued on this thread, on vectors of one length.
struct Pending {
  sunindextype n = 0;
  int count = 0;
  Op ops[kMaxPending];
  // Takes operation k off, the others in their order.
  void Erase(int k) {
    std::copy(ops + k + 1, ops + count, ops + k);
    --count;
  }
};
thread_local Pending pending;

// Over entries [i0, i1); the operation's fields in locals, which the stores through z
// cannot alias (so that the loops vectorize). Compiled twice, the AVX2 copy chosen at run
// time where the processor has it: four lanes, not SSE2's two, for the chunks in the
// first-level cache (kron_bench_vector_ops at 10⁵ entries: a linear sum 18 % and a scale
// 28 % faster). Without FMA, so that each entry is computed as before, to the bit. The
// norm's sum stays on two lanes: its masked form ran slower on four.
__attribute__((target_clones("avx2", "default"))) void Apply(const Op& op, sunindextype i0,
                                                             sunindextype i1) {
  double* const z = op.z;
  const double a = op.a, b = op.b;
  const double* const x = op.x[0];
  const double* const y = op.y;
  switch (op.kind) {
    case Op::Kind::kAxpby:
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * x[i] + b * y[i];
      break;
    case Op::Kind::kAxpbyConstX: {
      const double cx = op.c[0];
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * cx + b * y[i];
      break;
    }
    case Op::Kind::kAxpbyConstY: {
      const double cy = op.c[0];
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * x[i] + b * cy;
      break;
    }
    case Op::Kind::kScale:
      for (sunindextype i = i0; i < i1; ++i) z[i] = a * x[i];
      break;
    case Op::Kind::kConst:
      std::fill(z + i0, z + i1, a);
      break;
    case Op::Kind::kCaller:
      op.kernel(op.data, y, i0, i1, z);
      break;
    case Op::Kind::kCombination: {
      const double c0 = op.c[0];
      for (sunindextype i = i0; i < i1; ++i) z[i] = c0 * x[i];
      for (int j = 1; j < op.terms; ++j) {
        const double* const xj = op.x[j];
        const double cj = op.c[j];
        for (sunindextype i = i0; i < i1; ++i) z[i] = cj * xj[i] + 1.0 * z[i];
      }
      break;
    }
  }
}

// A norm sums each block of entries in four partial sums, then the blocks' totals in
// order: the same value whichever thread ran which block (and, up to one block, the sum of
// one long run of partial sums it was).
constexpr sunindextype kBlock = 16 * kChunk;
// Runs over fewer entries stay on the calling thread.
constexpr sunindextype kShared = 8 * kBlock;

// The helper threads of one thread's vector operations ([solver] threads − 1). At each
// run over kShared entries or more, helper k runs its share of the blocks while the
// calling thread runs the first share, and the call returns when all are done.
class Helpers {
 public:
  explicit Helpers(int count) {
    for (int k = 1; k <= count; ++k) threads_.emplace_back([this, k] { Serve(k); });
  }
  ~Helpers() {
    stop_.store(true, std::memory_order_relaxed);
    epoch_.fetch_add(1, std::memory_order_release);
    epoch_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  int size() const { return int(threads_.size()); }
  // f(k) for every share k = 0 (here) ... size() (the helpers).
  template <class F>
  void Run(F& f) {
    job_ = [](void* g, int k) { (*static_cast<F*>(g))(k); };
    job_data_ = &f;
    done_.store(0, std::memory_order_relaxed);
    epoch_.fetch_add(1, std::memory_order_release);
    epoch_.notify_all();
    f(0);
    for (int d; (d = done_.load(std::memory_order_acquire)) < size();) done_.wait(d);
  }

 private:
  void Serve(int k) {
    uint64_t seen = 0;
    for (;;) {
      epoch_.wait(seen, std::memory_order_acquire);
      seen = epoch_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_relaxed)) return;
      job_(job_data_, k);
      done_.fetch_add(1, std::memory_order_release);
      done_.notify_one();
    }
  }
  std::vector<std::thread> threads_;
  std::atomic<uint64_t> epoch_{0};
  std::atomic<int> done_{0};
  std::atomic<bool> stop_{false};
  void (*job_)(void*, int) = nullptr;
  void* job_data_ = nullptr;
};
thread_local std::unique_ptr<Helpers> helpers;

// Blocks [b0, b1) of a run: each chunk through every operation in the order they came,
// then the sum over it, whose total per block goes to totals[b].
void RunBlocks(const Op* ops, int count, sunindextype n, const SquareSum* sum, double* totals,
               sunindextype b0, sunindextype b1) {
  for (sunindextype b = b0; b < b1; ++b) {
    const sunindextype e0 = b * kBlock, e1 = std::min(n, e0 + kBlock);
    SquareSum part;
    if (sum) part = *sum;
    for (sunindextype i0 = e0; i0 < e1; i0 += kChunk) {
      const sunindextype i1 = std::min(e1, i0 + kChunk);
      for (int k = 0; k < count; ++k) Apply(ops[k], i0, i1);
      if (sum) part.Add(i0, i1);
    }
    if (sum) totals[b] = part.Total();
  }
}

// Runs the pending operations (its vectors of the pending length), and returns `sum`'s
// total over the same pass.
double Run(const SquareSum* sum) {
  Pending& p = pending;
  const sunindextype n = p.n;
  const int count = p.count;
  p.count = 0;  // before running: nothing below enqueues
  const sunindextype blocks = (n + kBlock - 1) / kBlock;
  thread_local std::vector<double> totals;
  if (sum) totals.resize(size_t(blocks));
  double* const t = totals.data();
  if (Helpers* h = helpers.get(); h != nullptr && n >= kShared) {
    const sunindextype shares = h->size() + 1;
    auto share = [&](int k) {
      RunBlocks(p.ops, count, n, sum, t, blocks * k / shares, blocks * (k + 1) / shares);
    };
    h->Run(share);
  } else {
    RunBlocks(p.ops, count, n, sum, t, 0, blocks);
  }
  double total = 0;
  if (sum)
    for (sunindextype b = 0; b < blocks; ++b) total += t[b];
  return total;
}

// A norm's mask (IDA's id vector: 1 for a differential variable, 0 for an algebraic one)
// held as a byte per entry, m_i > 0, so that the masked norms of every step read an
// eighth of what they would. Kept while nothing can have written the mask: an operation
// here with it as its result, its values handed out, or any operation of the serial
// vector's that writes, forgets it.
struct CompactMask {
  const double* m = nullptr;
  std::vector<uint8_t> on;
  void Forget() { m = nullptr, on = {}; }
  void ForgetIf(N_Vector v) {
    if (m != nullptr && v != nullptr && NV_DATA_S(v) == m) Forget();
  }
};
thread_local CompactMask compact_mask;

// Vectors whose values nothing reads (DiscardWrites, SolvedInPlace): the operations that
// write them are dropped. `solved`: the linear solver's answer is in `b`, and IDA's copy
// of x into b, which comes next, is nothing to do.
struct Unread {
  static constexpr int kMax = 4;
  const double* v[kMax] = {};
  int count = 0;
  const double* solved_x = nullptr;
  const double* solved_b = nullptr;
  bool Has(const double* x) const {
    return x != nullptr && std::find(v, v + count, x) != v + count;
  }
  void Add(const double* x) {
    if (!Has(x) && count < kMax) v[count++] = x;
  }
  void Forget(const double* x) {
    if (const auto at = std::find(v, v + count, x); at != v + count) *at = v[--count];
    if (solved_x == x || solved_b == x) solved_x = solved_b = nullptr;
  }
};
thread_local Unread unread;

// Vectors set to one constant (N_VConst) whose entries are not written until an operation
// or a pointer needs them in memory: IDA's correction of each step, zeroed as the step
// starts, which the predicted iterate reads (as y + 0) and the first Newton update
// overwrites (two passes over the unknowns a step). Operations that read one take its
// constant in place of its entries, the same arithmetic to the bit.
struct Constants {
  static constexpr int kMax = 4;
  double* v[kMax] = {};
  double c[kMax] = {};
  sunindextype n[kMax] = {};
  int count = 0;
  int Find(const double* x) const {
    for (int k = 0; k < count; ++k)
      if (v[k] == x) return k;
    return -1;
  }
  void Drop(int k) {
    --count;
    v[k] = v[count], c[k] = c[count], n[k] = n[count];
  }
};
thread_local Constants constants;

// A vector nothing reads, read: its values are stale. No call sequence of SUNDIALS 6.4's
// IDA with kron's Jacobian and linear solver does this; should one, it must not go on
// with the wrong values.
[[noreturn]] void ReadOfUnread() {
  std::fputs("kron: internal error: a vector operation read a vector whose writes were "
             "dropped (fast_vector_ops.h)\n",
             stderr);
  std::abort();
}

// Whether a pending caller's kernel reads z, at entries other chunks may have reached.
bool GatheredByPending(const Pending& p, const double* z) {
  for (int k = 0; k < p.count; ++k)
    if (p.ops[k].kind == Op::Kind::kCaller && p.ops[k].y == z) return true;
  return false;
}

// Whether `op` reads z.
bool Reads(const Op& op, const double* z) {
  const int xs = std::max(op.terms, 1);
  return op.y == z || std::find(op.x, op.x + xs, z) != op.x + xs;
}

void Enqueue(sunindextype n, const Op& op) {
  if (unread.count > 0) {
    for (int k = 0; k < unread.count; ++k)
      if (Reads(op, unread.v[k])) ReadOfUnread();
    if (unread.Has(op.z)) return;  // written for nothing
  }
  if (const int k = constants.Find(op.z); k >= 0) constants.Drop(k);  // written over
  if (op.z == unread.solved_b) unread.solved_x = unread.solved_b = nullptr;
  if (op.z == compact_mask.m) compact_mask.Forget();
  Pending& p = pending;
  if (p.count > 0 && (p.n != n || p.count == kMaxPending || GatheredByPending(p, op.z)))
    Run(nullptr);
  p.n = n;
  p.ops[p.count++] = op;
}

double* Data(N_Vector v) { return NV_DATA_S(v); }

// z ← c over its n entries, waiting with the others.
void EnqueueConst(double c, double* z, sunindextype n) {
  Op op;
  op.kind = Op::Kind::kConst;
  op.a = c, op.z = z;
  Enqueue(n, op);
}

// The constant's entries written, where they are needed in memory.
void Materialize(int k) {
  const double c = constants.c[k];
  double* const z = constants.v[k];
  const sunindextype n = constants.n[k];
  constants.Drop(k);
  EnqueueConst(c, z, n);
}
void MaterializeIf(const double* x) {
  if (const int k = constants.Find(x); k >= 0) Materialize(k);
}
void MaterializeAll() {
  while (constants.count > 0) Materialize(constants.count - 1);
}

// z's entries all c, unwritten (Constants).
void SetConstant(double c, N_Vector zv) {
  double* const z = Data(zv);
  if (unread.Has(z)) return;
  if (z == compact_mask.m) compact_mask.Forget();
  if (z == unread.solved_b) unread.solved_x = unread.solved_b = nullptr;
  int k = constants.Find(z);
  if (k < 0 && constants.count == Constants::kMax)  // written at once
    return EnqueueConst(c, z, NV_LENGTH_S(zv));
  if (k < 0) k = constants.count++;
  constants.v[k] = z, constants.c[k] = c, constants.n[k] = NV_LENGTH_S(zv);
}

void LinearSum(sunrealtype a, N_Vector xv, sunrealtype b, N_Vector yv, N_Vector zv) {
  const int kx = constants.Find(Data(xv)), ky = constants.Find(Data(yv));
  if (kx >= 0 && ky >= 0) return SetConstant(a * constants.c[kx] + b * constants.c[ky], zv);
  Op op;
  op.kind = Op::Kind::kAxpby;
  op.a = a, op.b = b, op.x[0] = Data(xv), op.y = Data(yv), op.z = Data(zv);
  if (kx >= 0) op.kind = Op::Kind::kAxpbyConstX, op.c[0] = constants.c[kx], op.x[0] = nullptr;
  if (ky >= 0) op.kind = Op::Kind::kAxpbyConstY, op.c[0] = constants.c[ky], op.y = nullptr;
  Enqueue(NV_LENGTH_S(zv), op);
}

void Scale(sunrealtype c, N_Vector xv, N_Vector zv) {
  if (c == 1.0 && Data(xv) == unread.solved_x && Data(zv) == unread.solved_b) {
    unread.solved_x = unread.solved_b = nullptr;  // b holds x's values
    return;
  }
  if (const int k = constants.Find(Data(xv)); k >= 0) return SetConstant(c * constants.c[k], zv);
  Op op;
  op.kind = Op::Kind::kScale;
  op.a = c, op.x[0] = Data(xv), op.z = Data(zv);
  Enqueue(NV_LENGTH_S(zv), op);
}

void Const(sunrealtype c, N_Vector zv) { SetConstant(c, zv); }

// z = c_0 X_0, then z = c_j X_j + z for j = 1, 2, ...: the very operations and order of
// SUNDIALS' fallback (a scale, then linear sums), so the result is the same to the bit.
// Beyond kMaxTerms vectors the rest are those linear sums. z may be X_0.
int LinearCombination(int nvec, sunrealtype* c, N_Vector* xv, N_Vector zv) {
  if (unread.Has(Data(zv))) return 0;  // written for nothing
  for (int j = 0; j < nvec; ++j) MaterializeIf(Data(xv[j]));
  Op op;
  op.kind = Op::Kind::kCombination;
  op.terms = std::min(nvec, kMaxTerms);
  for (int j = 0; j < op.terms; ++j) op.c[j] = c[j], op.x[j] = Data(xv[j]);
  op.z = Data(zv);
  Enqueue(NV_LENGTH_S(zv), op);
  for (int j = op.terms; j < nvec; ++j) LinearSum(c[j], xv[j], 1.0, zv, zv);
  return 0;
}

// Z_j = a X_j + b Y_j for j = 0, 1, ...: IDA's history update at every step, with
// Y_j = X_{j−1} just updated (phi[k] += e, phi[k−1] += phi[k], ...).
int LinearSumVectorArray(int nvec, sunrealtype a, N_Vector* xv, sunrealtype b, N_Vector* yv,
                         N_Vector* zv) {
  for (int j = 0; j < nvec; ++j) LinearSum(a, xv[j], b, yv[j], zv[j]);
  return 0;
}

// The sum of squares in the same pass as the pending operations when they run over
// vectors of its length (the norm IDA asks for next to the vectors just computed).
double WeightedSquareSum(N_Vector xv, N_Vector wv, N_Vector maskv) {
  SquareSum sum;
  sum.x = Data(xv), sum.w = Data(wv), sum.m = maskv ? Data(maskv) : nullptr;
  if (unread.Has(sum.x) || unread.Has(sum.w) || unread.Has(sum.m)) ReadOfUnread();
  for (const double* v : {sum.x, sum.w, sum.m}) MaterializeIf(v);
  const sunindextype n = NV_LENGTH_S(xv);
  if (pending.count > 0 && pending.n != n) Run(nullptr);
  if (sum.m != nullptr) {
    CompactMask& c = compact_mask;
    if (c.m != sum.m || c.on.size() != size_t(n)) {
      Run(nullptr);  // the mask as the pending operations leave it
      c.m = sum.m;
      c.on.resize(size_t(n));
      for (sunindextype i = 0; i < n; ++i) c.on[size_t(i)] = sum.m[i] > 0;
    }
    sum.on = c.on.data();
  }
  pending.n = n;
  return Run(&sum);
}

sunrealtype WSqrSumLocal(N_Vector x, N_Vector w) { return WeightedSquareSum(x, w, nullptr); }
sunrealtype WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {
  return WeightedSquareSum(x, w, id);
}
sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WeightedSquareSum(x, w, nullptr) / double(NV_LENGTH_S(x)));
}
sunrealtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WeightedSquareSum(x, w, id) / double(NV_LENGTH_S(x)));
}

// Every other operation of the serial vector, run after the pending ones.
const _generic_N_Vector_Ops& SerialOps(SUNContext ctx) {
  static const _generic_N_Vector_Ops ops = [ctx] {
    N_Vector v = N_VNewEmpty_Serial(0, ctx);
    _generic_N_Vector_Ops o = *v->ops;
    N_VDestroy(v);
    return o;
  }();
  return ops;
}
// Set by every UseFastVectorOps (a sweep's threads at once, hence atomic), to the same
// table.
std::atomic<const _generic_N_Vector_Ops*> serial_ops{nullptr};

// What a serial operation may do to the compact mask: forget it unless it only reads
// (the norms and reductions), or unless the one vector it hands out or frees is another.
enum class Touches { kAny, kNothing, kItsVector };

template <Touches T, class... A>
void ForgetMaskFor(A... a) {
  if constexpr (T == Touches::kItsVector) {
    (compact_mask.ForgetIf(a), ...);
    (unread.Forget(Data(a)), ...);  // freed, or its values read and written by pointer
  } else if constexpr (T == Touches::kAny) {
    compact_mask.Forget();
  }
}

template <auto Field, Touches T, class F>
struct AfterPending;
template <auto Field, Touches T, class R, class... A>
struct AfterPending<Field, T, R (*)(A...)> {
  static R Call(A... a) {
    if constexpr (T == Touches::kItsVector)
      (MaterializeIf(Data(a)), ...);
    else
      MaterializeAll();
    if (pending.count > 0) Run(nullptr);
    ForgetMaskFor<T>(a...);
    return (serial_ops.load(std::memory_order_acquire)->*Field)(a...);
  }
};
template <auto Field, Touches T = Touches::kAny>
void RunAfterPending(N_Vector_Ops ops) {
  using F = std::remove_reference_t<decltype(ops->*Field)>;
  if (ops->*Field != nullptr) ops->*Field = &AfterPending<Field, T, F>::Call;
}

}  // namespace

void FlushVectorOps() {
  MaterializeAll();
  if (pending.count > 0) Run(nullptr);
}

void SetVectorOpsThreads(int threads) {
  FlushVectorOps();
  const int count = std::max(threads, 1) - 1;
  if (count == (helpers ? helpers->size() : 0)) return;
  helpers.reset();
  if (count > 0) helpers = std::make_unique<Helpers>(count);
}

void EnqueueKernel(N_Vector x, N_Vector z, ChunkKernel kernel, const void* data) {
  Pending& p = pending;
  const double* const xd = Data(x);
  MaterializeIf(xd);
  // It reads x at any entry: x as every operation before it leaves it.
  for (int k = 0; k < p.count; ++k)
    if (p.ops[k].z == xd) {
      Run(nullptr);
      break;
    }
  Op op;
  op.kind = Op::Kind::kCaller;
  op.y = xd, op.z = Data(z), op.kernel = kernel, op.data = data;
  Enqueue(NV_LENGTH_S(z), op);
}

void DiscardWrites(N_Vector v) {
  const double* const z = Data(v);
  unread.Add(z);
  if (const int k = constants.Find(z); k >= 0) constants.Drop(k);
  // Its waiting writes that no waiting operation reads after them are dropped too (IDA's
  // first saved residual, which waits when the Jacobian declares the vector: the vector
  // is then never written, nor touched). From the last back, as a read sees them.
  Pending& p = pending;
  bool read_after = false;
  for (int k = p.count - 1; k >= 0; --k) {
    const bool reads = Reads(p.ops[k], z);
    if (p.ops[k].z == z && !read_after) p.Erase(k);
    read_after = read_after || reads;
  }
}

bool TakeNegation(N_Vector zv) {
  const double* const z = Data(zv);
  Pending& p = pending;
  for (int k = p.count - 1; k >= 0; --k) {
    const Op& op = p.ops[k];
    if (op.z == z) {
      if (op.kind != Op::Kind::kScale || op.a != -1.0 || op.x[0] != z) return false;
      p.Erase(k);
      return true;
    }
    if (Reads(op, z)) return false;
  }
  return false;
}

void SolvedInPlace(N_Vector x, N_Vector b) {
  DiscardWrites(x);
  unread.solved_x = Data(x), unread.solved_b = Data(b);
}

void UseFastVectorOps(N_Vector v) {
  const _generic_N_Vector_Ops& serial = SerialOps(v->sunctx);
  serial_ops.store(&serial, std::memory_order_release);
  using O = _generic_N_Vector_Ops;
  N_Vector_Ops ops = v->ops;
  *ops = serial;
  // Those that read or write the values, or hand them out, or free them.
  RunAfterPending<&O::nvdestroy, Touches::kItsVector>(ops);
  RunAfterPending<&O::nvgetarraypointer, Touches::kItsVector>(ops);
  RunAfterPending<&O::nvgetdevicearraypointer, Touches::kItsVector>(ops);
  RunAfterPending<&O::nvsetarraypointer>(ops);
  RunAfterPending<&O::nvprod>(ops);
  RunAfterPending<&O::nvdiv>(ops);
  RunAfterPending<&O::nvabs>(ops);
  RunAfterPending<&O::nvinv>(ops);
  RunAfterPending<&O::nvaddconst>(ops);
  RunAfterPending<&O::nvdotprod, Touches::kNothing>(ops);
  RunAfterPending<&O::nvmaxnorm, Touches::kNothing>(ops);
  RunAfterPending<&O::nvmin, Touches::kNothing>(ops);
  RunAfterPending<&O::nvwl2norm, Touches::kNothing>(ops);
  RunAfterPending<&O::nvl1norm, Touches::kNothing>(ops);
  RunAfterPending<&O::nvcompare>(ops);
  RunAfterPending<&O::nvinvtest>(ops);
  RunAfterPending<&O::nvconstrmask>(ops);
  RunAfterPending<&O::nvminquotient, Touches::kNothing>(ops);
  RunAfterPending<&O::nvscaleaddmulti>(ops);
  RunAfterPending<&O::nvdotprodmulti, Touches::kNothing>(ops);
  RunAfterPending<&O::nvscalevectorarray>(ops);
  RunAfterPending<&O::nvconstvectorarray>(ops);
  RunAfterPending<&O::nvwrmsnormvectorarray, Touches::kNothing>(ops);
  RunAfterPending<&O::nvwrmsnormmaskvectorarray, Touches::kNothing>(ops);
  RunAfterPending<&O::nvscaleaddmultivectorarray>(ops);
  RunAfterPending<&O::nvlinearcombinationvectorarray>(ops);
  RunAfterPending<&O::nvdotprodlocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvmaxnormlocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvminlocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvl1normlocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvinvtestlocal>(ops);
  RunAfterPending<&O::nvconstrmasklocal>(ops);
  RunAfterPending<&O::nvminquotientlocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvdotprodmultilocal, Touches::kNothing>(ops);
  RunAfterPending<&O::nvdotprodmultiallreduce, Touches::kNothing>(ops);
  RunAfterPending<&O::nvbufsize, Touches::kNothing>(ops);
  RunAfterPending<&O::nvbufpack, Touches::kNothing>(ops);
  RunAfterPending<&O::nvbufunpack>(ops);
  RunAfterPending<&O::nvprint, Touches::kNothing>(ops);
  RunAfterPending<&O::nvprintfile, Touches::kNothing>(ops);
  // Those that wait.
  ops->nvlinearsum = &LinearSum;
  ops->nvscale = &Scale;
  ops->nvconst = &Const;
  ops->nvlinearcombination = &LinearCombination;
  ops->nvlinearsumvectorarray = &LinearSumVectorArray;
  // The norms, in the pass of what waits.
  ops->nvwrmsnorm = &WrmsNorm;
  ops->nvwrmsnormmask = &WrmsNormMask;
  ops->nvwsqrsumlocal = &WSqrSumLocal;
  ops->nvwsqrsummasklocal = &WSqrSumMaskLocal;
}

}  // namespace kron::solver
