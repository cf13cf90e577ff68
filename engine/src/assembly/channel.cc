#include "channel.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "system.h"

namespace kron::assembly {

namespace {

// SplitMix64: a counter-based generator, a uniform in [0, 1) from (stream, sample).
double Uniform(uint64_t stream, long sample) {
  uint64_t z = stream * 0x9E3779B97F4A7C15ull + uint64_t(sample) * 0xD1B54A32D192ED03ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53;
}

}  // namespace

std::string ChannelProblem(const LinkChannel& c) {
  if (!(c.period >= 0)) return "period must be > 0 s";
  if (!(c.delay >= 0 && c.delay <= 1e3)) return "delay must be from 0 to 1000 s";
  if (!(c.loss >= 0 && c.loss <= 1)) return "loss must be a probability in [0, 1]";
  if (!(c.burst == 0 || c.burst >= 1)) return "burst (the mean run of lost samples) must be ≥ 1";
  if (c.period == 0 && (c.loss > 0 || c.burst > 0))
    return "loss and burst are of samples: they need a period";
  if (c.burst > 0 && c.loss >= 1) return "with loss 1 every sample is lost: burst does not apply";
  if (c.burst > 0 && c.loss > c.burst / (1 + c.burst))
    return "losses in bursts of " + std::to_string(c.burst) +
           " samples on average can be at most " + std::to_string(c.burst / (1 + c.burst)) +
           " of the samples";
  return "";
}

void Channels::Bind(const std::vector<EdgeBlock>& edges) {
  taps_.clear(), groups_.clear(), sources_.clear();
  std::map<long, size_t> source_of;
  std::map<std::tuple<double, double, double, double, uint64_t, bool>, size_t> group_of;
  for (size_t bi = 0; bi < edges.size(); ++bi) {
    const EdgeBlock& e = edges[bi];
    if (e.channel.empty()) continue;
    const size_t w = 2 * e.nq;
    for (size_t k = 0; k < e.count; ++k) {
      const LinkChannel& c = e.channel[k];
      if (c.ideal()) continue;
      const auto key = std::make_tuple(c.period, c.delay, c.loss, c.burst, c.seed, c.own_sent);
      auto [g, added] = group_of.try_emplace(key, groups_.size());
      if (added) groups_.push_back({c, 1, {}, {}, {}});
      for (size_t end = 0; end < 2; ++end)
        for (size_t j = 0; j < w; ++j) {
          const bool own = (j < e.nq) == (end == 0);
          if (own && !c.own_sent) continue;  // read live
          const long var = e.pot[k * w + j];
          auto [s, fresh] = source_of.try_emplace(var, sources_.size());
          if (fresh) sources_.push_back(var);
          groups_[g->second].taps.push_back(taps_.size());
          groups_[g->second].bad.push_back(0);
          taps_.push_back({bi, k, end, j, e.line[k], s->second, g->second, own});
        }
    }
  }
}

double& Channels::ViewOf(std::vector<EdgeBlock>& edges, const Tap& tp) {
  EdgeBlock& e = edges[tp.block];
  return e.view[(tp.k * 2 + tp.end) * 2 * e.nq + tp.j];
}

double Channels::MaxStep() const {
  double m = HUGE_VAL;
  for (const Group& g : groups_)
    if (g.channel.period == 0 && g.channel.delay > 0) m = std::min(m, g.channel.delay);
  return m;
}

bool Channels::Lost(const LinkChannel& c, uint64_t stream, long sample, uint8_t* bad) {
  if (c.loss <= 0) return false;
  if (c.loss >= 1) return true;
  const double u = Uniform(stream, sample);
  if (c.burst <= 0) return u < c.loss;  // independent losses
  // Gilbert: bad → good with r = 1 / burst, good → bad with p = loss r / (1 − loss), so
  // that the bad state's long-run share is the loss fraction.
  const double r = 1.0 / c.burst, p = c.loss * r / (1 - c.loss);
  *bad = *bad ? (u >= r) : (u < p);
  return *bad;
}

void Channels::Start(std::vector<EdgeBlock>& edges, double t, const double* y, const double* yp,
                     const std::vector<uint8_t>& differential) {
  if (taps_.empty()) return;
  active_ = true;
  for (Group& g : groups_) {
    g.algebraic = false;
    for (size_t ti : g.taps) {
      const Tap& tp = taps_[ti];
      const EdgeBlock& e = edges[tp.block];
      for (size_t i = 0; i < e.nq; ++i)
        g.algebraic |= !differential[size_t(e.rows()[tp.k * 2 * e.nq + tp.end * e.nq + i])];
    }
  }
  for (EdgeBlock& e : edges) {
    if (e.channel.empty()) continue;
    const size_t w = 2 * e.nq;
    e.view.assign(e.count * 2 * w, 0.0);
    e.heard.assign(e.count * 2, 1);
    for (size_t k = 0; k < e.count; ++k) {
      for (size_t end = 0; end < 2; ++end) {
        for (size_t j = 0; j < w; ++j) e.view[(k * 2 + end) * w + j] = y[e.pot[k * w + j]];
        // Before the run, some sample got through, unless every sample is lost.
        e.heard[k * 2 + end] = e.channel[k].loss < 1;
      }
    }
  }
  for (size_t gi = 0; gi < groups_.size(); ++gi) {
    Group& g = groups_[gi];
    g.pending.clear();
    g.next_sample = g.channel.period > 0 ? long(std::floor(t / g.channel.period + 1e-9)) + 1 : 0;
    // The Gilbert states start in their long-run distribution.
    for (size_t i = 0; i < g.taps.size(); ++i) {
      g.bad[i] = g.channel.burst > 0 && Uniform(Stream(g, taps_[g.taps[i]]), -1) < g.channel.loss;
    }
  }
  // Continuous delayed links: a history constant before t.
  max_delay_ = 0;
  for (const Group& g : groups_)
    if (g.channel.period == 0) max_delay_ = std::max(max_delay_, g.channel.delay);
  hist_t_.clear(), hist_y_.clear(), hist_yp_.clear();
  t0_ = t;
  if (max_delay_ > 0) Accept(t, y, yp);
}

void Channels::Restart(double t, const double* y, const double* yp) {
  if (!active_ || max_delay_ <= 0 || hist_t_.empty() || hist_t_.back() != t) return;
  for (size_t s = 0; s < sources_.size(); ++s)
    hist_y_.back()[s] = y[sources_[s]], hist_yp_.back()[s] = yp[sources_[s]];
}

void Channels::Accept(double t, const double* y, const double* yp) {
  if (!active_ || max_delay_ <= 0) return;
  if (!hist_t_.empty() && t <= hist_t_.back()) return;
  std::vector<double> v(sources_.size()), d(sources_.size());
  for (size_t s = 0; s < sources_.size(); ++s) v[s] = y[sources_[s]], d[s] = yp[sources_[s]];
  hist_t_.push_back(t), hist_y_.push_back(std::move(v)), hist_yp_.push_back(std::move(d));
  // Keep what t' − delay can still reach: everything after the last point before t − τmax.
  while (hist_t_.size() > 2 && hist_t_[1] <= t - max_delay_)
    hist_t_.pop_front(), hist_y_.pop_front(), hist_yp_.pop_front();
}

double Channels::History(size_t source, double s) const {
  // Before the run, its initial state, constant.
  if (s <= hist_t_.front() || s <= t0_) return hist_y_.front()[source];
  if (s >= hist_t_.back()) return hist_y_.back()[source];
  const size_t j = size_t(std::upper_bound(hist_t_.begin(), hist_t_.end(), s) - hist_t_.begin());
  const double t0 = hist_t_[j - 1], t1 = hist_t_[j], h = t1 - t0, u = (s - t0) / h;
  const double y0 = hist_y_[j - 1][source], y1 = hist_y_[j][source];
  const double d0 = hist_yp_[j - 1][source], d1 = hist_yp_[j][source];
  // Cubic Hermite from the values and slopes at both ends.
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * h * d0 + (-2 * u3 + 3 * u2) * y1 +
         (u3 - u2) * h * d1;
}

void Channels::Apply(std::vector<EdgeBlock>& edges, double t) {
  if (!active_ || max_delay_ <= 0) return;
  for (const Group& g : groups_) {
    if (g.channel.period > 0 || g.channel.delay <= 0) continue;
    for (size_t ti : g.taps)
      ViewOf(edges, taps_[ti]) = History(taps_[ti].source, t - g.channel.delay);
  }
}

double Channels::NextEvent(double t) const {
  double next = HUGE_VAL;
  if (!active_) return next;
  auto take = [&](double c) {
    if (c > t) next = std::min(next, c);
  };
  for (const Group& g : groups_) {
    if (g.channel.period <= 0) continue;
    take(double(g.next_sample) * g.channel.period);
    for (const Group::Batch& b : g.pending) take(b.arrival);
  }
  return next;
}

void Channels::Deliver(std::vector<EdgeBlock>& edges, Group& g, const Group::Batch& b) {
  for (size_t i = 0; i < g.taps.size(); ++i) {
    if (b.lost[i]) continue;
    const Tap& tp = taps_[g.taps[i]];
    ViewOf(edges, tp) = b.values[i];
    if (!tp.own) edges[tp.block].heard[tp.k * 2 + tp.end] = 1;
  }
}

bool Channels::Advance(std::vector<EdgeBlock>& edges, double t, const double* y, bool* algebraic) {
  *algebraic = false;
  if (!active_) return false;
  bool changed = false;
  const double eps = 1e-12 * std::max(1.0, std::abs(t));
  for (Group& g : groups_) {
    if (g.channel.period <= 0) continue;
    // Arrivals due now, then the tick's samples (which, undelayed, arrive at once).
    while (!g.pending.empty() && g.pending.front().arrival <= t + eps) {
      Deliver(edges, g, g.pending.front());
      g.pending.pop_front();
      changed = true, *algebraic |= g.algebraic;
    }
    if (double(g.next_sample) * g.channel.period > t + eps) continue;
    Group::Batch b{t + g.channel.delay, std::vector<double>(g.taps.size()),
                   std::vector<uint8_t>(g.taps.size())};
    for (size_t i = 0; i < g.taps.size(); ++i) {
      const Tap& tp = taps_[g.taps[i]];
      b.values[i] = y[sources_[tp.source]];
      // An end's own value as sent goes with the other end's (one stream per end):
      // time-stamped comparisons stay paired when a sample is lost.
      b.lost[i] = Lost(g.channel, Stream(g, tp), g.next_sample, &g.bad[i]);
    }
    ++g.next_sample;
    if (g.channel.delay <= 0) {
      Deliver(edges, g, b);
      changed = true, *algebraic |= g.algebraic;
    } else {
      g.pending.push_back(std::move(b));
    }
  }
  return changed;
}

}  // namespace kron::assembly
