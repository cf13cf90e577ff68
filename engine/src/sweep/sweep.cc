// A sweep's cases: their indices over the axes, the study each reuses, their runs in a
// pool of threads, their rows (sweep.h).
#include "kron/engine/sweep.h"

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <list>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "../io/number.h"
#include "../io/regular_file.h"
#include "kron/engine/error.h"
#include "kron/engine/simulation.h"
#include "sweep_axes.h"
#include "sweep_metrics.h"
#include "sweep_spec.h"

namespace kron {

struct Sweep::Impl {
  sweep::Spec spec;
  const PluginRegistry* registry = nullptr;
  Scenario base_scenario;
  Network network;
  std::shared_ptr<const Study> base;
  std::vector<sweep::ResolvedAxis> axes;
  long place_axis = -1;
  size_t cases = 0;
  std::string fingerprint;
  // The studies of the placements met lately (bound once per distinct placement).
  std::mutex studies_mutex, build_mutex;
  std::list<std::pair<size_t, std::shared_ptr<const Study>>> studies;

  // The element of every axis in case `index`: the first axis varies slowest.
  std::vector<size_t> Elements(size_t index) const {
    if (index >= cases)
      throw Error(spec.path + ": case " + std::to_string(index) + " is out of range: the sweep " +
                  "has " + std::to_string(cases) + " cases (0 to " + std::to_string(cases - 1) +
                  ")");
    std::vector<size_t> k(axes.size());
    for (size_t a = axes.size(); a-- > 0;) {
      k[a] = spec.zip ? index : index % axes[a].size();
      if (!spec.zip) index /= axes[a].size();
    }
    return k;
  }

  // The axes' values at those elements, as the table writes them.
  std::vector<std::string> Labels(const std::vector<size_t>& k) const {
    std::vector<std::string> out;
    for (size_t a = 0; a < k.size(); ++a) out.push_back(axes[a].Label(k[a]));
    return out;
  }

  std::shared_ptr<const Study> StudyOf(size_t placement) {
    if (place_axis < 0) return base;
    {
      std::lock_guard<std::mutex> lock(studies_mutex);
      for (auto it = studies.begin(); it != studies.end(); ++it)
        if (it->first == placement) {
          studies.splice(studies.begin(), studies, it);  // most recent first
          return studies.front().second;
        }
    }
    Scenario sc = base_scenario;
    axes[size_t(place_axis)].Place(placement, &sc);
    std::shared_ptr<const Study> study;
    {
      std::lock_guard<std::mutex> lock(build_mutex);  // plugins bind one study at a time
      study = Study::Build(network, sc, *registry);
    }
    std::lock_guard<std::mutex> lock(studies_mutex);
    studies.emplace_front(placement, study);
    if (studies.size() > 16) studies.pop_back();
    return study;
  }
};

namespace {

// A case's recorded rows (SweepOptions::series).
class SeriesRecorder : public Observer {
 public:
  void Start(const Study&, const RecordLayout& layout) override { s_->columns = layout.columns; }
  void Row(double t, const std::vector<double>& values) override {
    s_->t.push_back(t);
    s_->values.insert(s_->values.end(), values.begin(), values.end());
  }
  std::shared_ptr<const SweepSeries> series() const { return s_; }

 private:
  std::shared_ptr<SweepSeries> s_ = std::make_shared<SweepSeries>();
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  return all.str();
}

// FNV-1a, 64 bits, in hex: stable across builds and machines.
std::string Digest(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// A CSV field: quoted when it holds a comma, a quote or a newline (newlines become spaces).
std::string Field(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* const kMetricColumns[] = {
    "f_final_hz",      "f_nadir_hz",       "t_nadir_s",         "rocof_max_hz_s",
    "settling_time_s", "line_loading_max", "sharing_error_max", "gamma_initial",
    "steps",           "wall_s",           "simulate_s"};

}  // namespace

Sweep::Sweep() : impl_(std::make_unique<Impl>()) {}
Sweep::~Sweep() = default;

std::unique_ptr<Sweep> Sweep::Read(const std::string& path, const PluginRegistry& registry) {
  const std::string why = io::NotARegularFile(path);
  if (why == "no such file") throw Error(path + ": no such sweep file");
  if (!why.empty()) throw Error(path + ": cannot open sweep file: " + why);
  return Parse(ReadText(path), std::filesystem::path(path).parent_path().string(), path, registry);
}

std::unique_ptr<Sweep> Sweep::Parse(const std::string& text, const std::string& base_dir,
                                    const std::string& name, const PluginRegistry& registry) {
  std::unique_ptr<Sweep> s(new Sweep());
  Impl& m = *s->impl_;
  m.spec = sweep::ReadSpec(text, name, base_dir);
  m.registry = &registry;
  const std::string& sc_path = m.spec.scenario_path;
  try {
    m.base_scenario = ReadScenario(sc_path);
  } catch (const Error& e) {
    throw Error(m.spec.scenario_where + ": the base scenario: " + e.what());
  }
  if (m.base_scenario.network_path.empty())
    throw Error(m.spec.scenario_where + ": the base scenario " + sc_path + " names no network");
  m.network = ReadAnyNetwork(m.base_scenario.network_path);
  m.base = Study::Build(m.network, m.base_scenario, registry);
  for (size_t a = 0; a < m.spec.axes.size(); ++a) {
    m.axes.emplace_back(m.spec.axes[a], a, m.spec.seed, *m.base);
    if (m.spec.axes[a].kind == sweep::Axis::Kind::kPlace) {
      if (m.place_axis >= 0)
        throw Error(m.spec.axes[a].where + ": a sweep places units along one axis only");
      m.place_axis = long(a);
    }
  }
  if (m.place_axis >= 0) m.base = m.StudyOf(0);
  m.cases = m.spec.zip ? m.axes[0].size() : 1;
  for (const sweep::ResolvedAxis& a : m.axes) {
    if (m.spec.zip && a.size() != m.cases)
      throw Error(a.spec().where + ": combine = \"zip\" needs axes of one length: this one has " +
                  std::to_string(a.size()) + " elements, the first " + std::to_string(m.cases));
    if (!m.spec.zip) {
      if (double(m.cases) * double(a.size()) > 1e12)
        throw Error(a.spec().where + ": the product of the axes exceeds 10^12 cases");
      m.cases *= a.size();
    }
  }
  m.fingerprint = Digest(text + '\0' + ReadText(sc_path));
  return s;
}

const std::string& Sweep::path() const { return impl_->spec.path; }
const std::string& Sweep::name() const { return impl_->spec.name; }
const std::string& Sweep::fingerprint() const { return impl_->fingerprint; }
size_t Sweep::size() const { return impl_->cases; }
const Study& Sweep::base() const { return *impl_->base; }

std::vector<std::string> Sweep::Columns() const {
  std::vector<std::string> c = {"case"};
  for (const sweep::ResolvedAxis& a : impl_->axes) c.push_back(a.spec().name);
  c.push_back("status");
  c.push_back("error");
  for (const char* m : kMetricColumns) c.emplace_back(m);
  return c;
}

std::vector<std::string> Sweep::CaseParams(size_t index) const {
  return impl_->Labels(impl_->Elements(index));
}

SweepRow Sweep::Run(size_t index, const SweepOptions& options,
                    const std::vector<Observer*>& observers) const {
  Impl& m = *impl_;
  SweepRow row;
  row.index = index;
  const std::vector<size_t> k = m.Elements(index);
  row.params = m.Labels(k);
  const auto start = std::chrono::steady_clock::now();
  try {
    std::shared_ptr<const Study> study = m.StudyOf(m.place_axis < 0 ? 0 : k[size_t(m.place_axis)]);
    Context context(*study);
    double last_event = 0;
    for (const EventSpec& e : context.events()) last_event = std::max(last_event, e.t);
    for (size_t a = 0; a < m.axes.size(); ++a) m.axes[a].Apply(k[a], &context, &last_event);
    context.StartSupervisors();
    sweep::Metrics metrics(context, m.spec.metrics, last_event, options.case_timeout);
    SeriesRecorder recorder;
    std::vector<Observer*> all = {&metrics};
    if (options.series) all.push_back(&recorder), row.series = recorder.series();
    all.insert(all.end(), observers.begin(), observers.end());
    const SimulationResult r = Simulate(*study, context, all);
    row.has_metrics = true;
    row.metrics = metrics.result();
    row.metrics.simulate_s = r.stats.wall_s;
    row.status = r.ok ? "ok" : metrics.timed_out() ? "timeout" : "failed";
    if (metrics.timed_out())
      row.error = "exceeded the case timeout of " + io::Exact(options.case_timeout) +
                  " s at t = " + io::Exact(r.t_reached) + " s";
    else
      row.error = r.error;
  } catch (const std::exception& e) {
    row.status = "failed";
    row.error = e.what();
  }
  row.metrics.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

void Sweep::Run(const std::vector<size_t>& cases, const SweepOptions& options,
                const std::function<void(const SweepRow&)>& done) const {
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex done_mutex;
  std::exception_ptr failed;
  auto work = [&] {
    for (size_t i; !stop && (i = next++) < cases.size();) {
      const SweepRow row = Run(cases[i], options);
      std::lock_guard<std::mutex> lock(done_mutex);
      if (stop) break;
      try {
        done(row);
      } catch (...) {
        failed = std::current_exception();
        stop = true;
      }
    }
  };
  const int jobs = std::max(1, options.jobs);
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (failed) std::rethrow_exception(failed);
}

std::string SweepCsvHeader(const Sweep& sweep) {
  std::string line;
  for (const std::string& c : sweep.Columns()) line += (line.empty() ? "" : ",") + Field(c);
  return line;
}

std::string SweepCsvRow(const SweepRow& row) {
  std::string line = std::to_string(row.index);
  for (const std::string& p : row.params) line += "," + Field(p);
  line += "," + row.status + "," + Field(row.error);
  const SweepMetrics& m = row.metrics;
  const bool ok = row.status == "ok";
  for (double v : {m.f_final_hz, m.f_nadir_hz, m.t_nadir_s, m.rocof_max_hz_s, m.settling_time_s,
                   m.line_loading_max, m.sharing_error_max, m.gamma_initial})
    line += "," + (ok && std::isfinite(v) ? io::Exact(v) : std::string());  // NaN: empty
  line += "," + (row.has_metrics ? std::to_string(m.steps) : std::string());
  line += "," + io::Exact(m.wall_s) + "," + (row.has_metrics ? io::Exact(m.simulate_s) : std::string());
  return line;
}

std::vector<std::string> SweepCsvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (ch == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"')
      out.back() += '"', ++i;
    else if (ch == '"')
      quoted = !quoted;
    else if (ch == ',' && !quoted)
      out.emplace_back();
    else
      out.back() += ch;
  }
  return out;
}

}  // namespace kron
