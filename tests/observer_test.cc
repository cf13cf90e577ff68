// Observers: what a run reports while it runs, and a run stopped by its observer.
#include "kron/engine/observer.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "kron/engine/error.h"
#include "kron/engine/simulation.h"
#include "test_util.h"

namespace kron {
namespace {

using test::TempDir;

// Keeps everything it is told.
struct Recorder : Observer {
  RecordLayout layout;
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  std::vector<StepReport> steps;
  std::vector<EventReport> events;
  int started = 0, finished = 0;
  bool finished_ok = false;
  void Start(const Study&, const RecordLayout& l) override { layout = l, ++started; }
  void Row(double time, const std::vector<double>& values) override {
    t.push_back(time), rows.push_back(values);
  }
  void Step(const StepReport& s) override { steps.push_back(s); }
  void Event(const EventReport& e) override { events.push_back(e); }
  void Finish(const Study&, const SimulationResult& r) override { ++finished, finished_ok = r.ok; }
};

std::string StepScenario(const TempDir& dir, const std::string& record = "") {
  return test::DroopScenario(dir, test::Ieee37(), "rating / 3.7699111843", "0.6 * rating",
                             "[[event]]\nt = 0.5\nselect = \"loaded\"\nparam = \"P_star\"\n"
                             "scale = 1.2\n[solver]\nt_end = 1\n[record]\ninterval = 0.1\n"
                             "buses = [\"DG799\", \"701\"]\n" +
                                 record);
}

TEST(Observer, SeesRowsStepsAndEvents) {
  TempDir dir;
  auto study = test::BuildStudy(StepScenario(dir));
  Recorder rec;
  const SimulationResult r = Simulate(*study, {&rec});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(rec.started, 1);
  EXPECT_EQ(rec.finished, 1);
  EXPECT_TRUE(rec.finished_ok);
  const std::vector<std::string> columns{"omega:DG799", "omega:701", "P_e:DG799", "P_e:701"};
  EXPECT_EQ(rec.layout.columns, columns);
  ASSERT_EQ(rec.t.size(), 11u);  // t = 0, 0.1, ..., 1
  for (size_t i = 0; i < rec.t.size(); ++i) {
    EXPECT_NEAR(rec.t[i], 0.1 * double(i), 1e-12);
    ASSERT_EQ(rec.rows[i].size(), columns.size());
  }
  // The last row is the final state: the synchronized frequency and bus 701's load,
  // scaled by 1.2 at t = 0.5 s.
  EXPECT_NEAR(rec.rows.back()[0], r.omega[study->network().BusIndex("DG799", "")], 1e-6);
  EXPECT_NEAR(rec.rows.back()[3], -0.63 * 1.2, 1e-7);
  // One report per step, counted as the summary counts them, in time order.
  ASSERT_EQ(long(rec.steps.size()), r.stats.steps);
  for (size_t i = 0; i < rec.steps.size(); ++i) {
    EXPECT_EQ(rec.steps[i].steps, long(i) + 1);
    EXPECT_GT(rec.steps[i].h, 0);
    EXPECT_GE(rec.steps[i].order, 1);
    EXPECT_LT(rec.steps[i].worst_error, 0);  // only with [record] steps = true
    if (i > 0) {
      EXPECT_GT(rec.steps[i].t, rec.steps[i - 1].t);
    }
  }
  EXPECT_DOUBLE_EQ(rec.steps.back().t, 1.0);
  ASSERT_EQ(rec.events.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.events[0].t, 0.5);
  EXPECT_EQ(rec.events[0].action, "set");
  EXPECT_NE(rec.events[0].where.find("scenario.toml:"), std::string::npos);
}

TEST(Observer, StepErrorsWithRecordSteps) {
  TempDir dir;
  auto study = test::BuildStudy(StepScenario(dir, "steps = true\n"));
  Recorder rec;
  ASSERT_TRUE(Simulate(*study, {&rec}).ok);
  ASSERT_FALSE(rec.steps.empty());
  for (const StepReport& s : rec.steps) {
    EXPECT_GE(s.worst_error, 0);
    EXPECT_NE(s.worst_variable.find(" at bus "), std::string::npos) << s.worst_variable;
  }
}

// Throws at its fourth row.
struct Quitter : Observer {
  int rows = 0;
  void Row(double, const std::vector<double>&) override {
    if (++rows == 4) throw std::runtime_error("enough rows");
  }
};

TEST(Observer, ThatThrowsStopsTheRunAndTheRowsStay) {
  TempDir dir;
  auto study = test::BuildStudy(StepScenario(dir));
  ResultFiles files(dir.Path("out"));
  Quitter quitter;
  Recorder rec;
  const SimulationResult r = Simulate(*study, {&files, &quitter, &rec});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("an observer stopped the run at t = 0.3 s: enough rows"),
            std::string::npos)
      << r.error;
  EXPECT_NEAR(r.t_reached, 0.3, 0.1);
  // Every observer finished; the file writer kept the four rows it was given.
  EXPECT_EQ(rec.finished, 1);
  EXPECT_FALSE(rec.finished_ok);
  EXPECT_EQ(rec.rows.size(), 3u);  // the quitter stopped the fourth before it came here
  std::ifstream csv(dir.Path("out/timeseries.csv"));
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 4);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir.Path("out/summary.json")));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("enough rows"), std::string::npos);
}

// An observer that cannot start refuses the run; those started before it finish, failed.
struct NoStart : Observer {
  void Start(const Study&, const RecordLayout&) override { throw Error("cannot write there"); }
};

TEST(Observer, ThatCannotStartRefusesTheRun) {
  TempDir dir;
  auto study = test::BuildStudy(StepScenario(dir));
  Recorder first;
  NoStart refuses;
  test::ExpectError([&] { Simulate(*study, {&first, &refuses}); }, {"cannot write there"});
  EXPECT_EQ(first.started, 1);
  EXPECT_EQ(first.finished, 1);
  EXPECT_FALSE(first.finished_ok);
  EXPECT_TRUE(first.rows.empty());
}

}  // namespace
}  // namespace kron
