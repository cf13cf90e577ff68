// The links of communication layers as a network carries them (docs/formats.md, [[layer]]
// keys period, delay, loss, burst, seed, own_value; a link file's columns per link).
//
// Each end of a link evaluates the link's model with a *view* of the link's potentials:
// its own as they are now (own_value = "live", the default) or as it sent them (own_value
// = "sent"), and the other end's as it received them. The engine takes from each
// evaluation the flow into that end. An end that never received anything carries no flow
// (loss = 1 is the link failed). Received values are constants for the integrator (their
// entries of the Jacobian are zero).
//
//  - delay τ > 0, continuous (no period): the value used at t is the sender's at t − τ,
//    read from a history of the sender's potentials at IDA's accepted steps (cubic
//    Hermite between them, from y and y'); the run's history before t = 0 is its initial
//    state. IDA's steps are capped at the smallest such τ, so that t − τ never lies
//    beyond the last accepted step: the delayed values never depend on the step being
//    computed.
//  - period T > 0: every layer clock tick t_k = k T (one clock per period, shared by its
//    links) the senders' potentials are sampled at the step IDA ends on t_k; a sample
//    arrives τ later (at once when τ = 0) unless lost, and is held until the next one
//    arrives. An arrival changes the residual discontinuously: where it enters only
//    the rows of differential variables (a controller's ż jumps, its z does not) IDA
//    goes on from the arrival, whose time it stops on; where it enters an algebraic
//    row, the run re-initializes there as at an event.
//  - loss: each sample of a direction is lost with probability `loss`, independently, or
//    in bursts (a two-state Gilbert channel: lost in the bad state; mean run of losses
//    `burst` samples, long-run loss fraction `loss`), drawn from a counter-based
//    generator of (seed, link, direction, sample): the same scenario gives the same run,
//    bit for bit, whatever else changes.
#ifndef KRON_ENGINE_SRC_ASSEMBLY_CHANNEL_H_
#define KRON_ENGINE_SRC_ASSEMBLY_CHANNEL_H_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "kron/engine/scenario.h"

namespace kron::assembly {

struct EdgeBlock;

// Why a link's channel is impossible ("" : it is not): a loss or burst without a period,
// a burst with loss 1, losses in bursts of `burst` more frequent than burst / (1 + burst).
std::string ChannelProblem(const LinkChannel& c);

class Channels {
 public:
  Channels() = default;
  // A copy (a steady-state solver's, a context's) starts inactive: its links are ideal.
  Channels(const Channels& o) : taps_(o.taps_), groups_(o.groups_), sources_(o.sources_) {}
  Channels& operator=(const Channels& o) {
    taps_ = o.taps_, groups_ = o.groups_, sources_ = o.sources_;
    active_ = false;
    return *this;
  }

  // From the edge blocks' per-link channels (EdgeBlock::channel): the taps and clocks.
  void Bind(const std::vector<EdgeBlock>& edges);
  bool empty() const { return taps_.empty(); }
  bool active() const { return active_; }
  // The smallest delay of a continuous delayed link (IDA's largest step), or +inf.
  double MaxStep() const;

  // The run starts at t with (y, y'): histories constant before t; every end has heard the
  // other unless its loss is 1.
  void Start(std::vector<EdgeBlock>& edges, double t, const double* y, const double* yp,
             const std::vector<uint8_t>& differential);
  void Stop() { active_ = false; }
  // Continuous delayed links: their views at t from the history.
  void Apply(std::vector<EdgeBlock>& edges, double t);
  // After each accepted step: the senders' values enter the history.
  void Accept(double t, const double* y, const double* yp);
  // After a re-initialization at t: the history's point at t becomes the state after it.
  void Restart(double t, const double* y, const double* yp);
  // The next sample or arrival after t (+inf: none).
  double NextEvent(double t) const;
  // The samples and arrivals due at t (the integrator is there). True: a view changed;
  // *algebraic: a changed view's flow enters the row of an algebraic variable.
  bool Advance(std::vector<EdgeBlock>& edges, double t, const double* y, bool* algebraic);

  // Whether sample `sample` of stream `stream` is lost; *bad: the Gilbert state, updated.
  static bool Lost(const LinkChannel& c, uint64_t stream, long sample, uint8_t* bad);

 private:
  // One entry of one end's view that the channel supplies.
  struct Tap {
    size_t block, k, end, j;  // edge block, link, end (0 from, 1 to), potential (0..2nq)
    size_t link;              // the link's index in its layer (EdgeBlock::line), not its place
    size_t source;            // index into sources_ (the sender's global variable)
    size_t group;             // index into groups_
    bool own;                 // the end's own potential (never lost)
  };
  // The links of one (period, delay, loss) kind: its clock, its pending samples.
  struct Group {
    LinkChannel channel;
    long next_sample = 1;  // k of the next tick t_k = k T
    struct Batch {
      double arrival;
      std::vector<double> values;  // per tap of the group
      std::vector<uint8_t> lost;   // per tap
    };
    std::deque<Batch> pending;
    std::vector<size_t> taps;  // indices into taps_
    std::vector<uint8_t> bad;  // Gilbert state per tap (its direction's)
    bool algebraic = false;    // a tap's end has a flow row of an algebraic variable
  };
  void Deliver(std::vector<EdgeBlock>& edges, Group& g, const Group::Batch& b);
  // The loss draws of a tap: one stream per link end (its own and received values alike),
  // by the link's index in its layer, so that they do not follow where the link is laid out.
  static uint64_t Stream(const Group& g, const Tap& tp) {
    return g.channel.seed * 1000003u + (tp.block << 40) + tp.link * 2 + tp.end;
  }
  // The entry of the end's view a tap supplies.
  static double& ViewOf(std::vector<EdgeBlock>& edges, const Tap& tp);
  double History(size_t source, double s) const;

  std::vector<Tap> taps_;
  std::vector<Group> groups_;
  std::vector<long> sources_;  // the senders' global variables
  // The history of the continuous delayed links' senders: per accepted step, y and y'.
  std::deque<double> hist_t_;
  std::deque<std::vector<double>> hist_y_, hist_yp_;
  double max_delay_ = 0, t0_ = 0;  // the longest continuous delay; the run's start
  bool active_ = false;
};

}  // namespace kron::assembly

#endif  // KRON_ENGINE_SRC_ASSEMBLY_CHANNEL_H_
