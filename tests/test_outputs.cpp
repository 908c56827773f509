// The outputs of a run: the claims' verdicts, the CSV files, summary.json, the figures, the
// report and the atomic output directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tmtj/analysis/claims.hpp"
#include "tmtj/control/status.hpp"
#include "tmtj/io/csv.hpp"
#include "tmtj/io/experiment.hpp"
#include "tmtj/io/metrics_table.hpp"
#include "tmtj/io/output_dir.hpp"
#include "tmtj/io/plot.hpp"
#include "tmtj/io/report.hpp"
#include "tmtj/io/summary_json.hpp"

namespace fs = std::filesystem;
using namespace tmtj;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// ---- synthetic metrics ----------------------------------------------------------------------

/// Metrics with the numbers the claims read; the rest sized for two joints, two axes.
Metrics metrics(double rms_after, double energy = 100.0, double variation = 100.0,
                double max_error = 0.05, double max_after = kNaN) {
  Metrics m;
  m.rms_error = 2.0 * rms_after;
  m.max_error = max_error;
  m.rms_error_after = rms_after;
  m.max_error_after = std::isnan(max_after) ? 2.0 * rms_after : max_after;
  m.peak_torque = Eigen::Vector2d(10.0, 5.0);
  m.energy = energy;
  m.torque_variation = Eigen::Vector2d(0.75 * variation, 0.25 * variation);
  m.mean_kt_after = Eigen::Vector2d(0.9, 0.9);
  m.samples = 2001;
  return m;
}

void put(MetricsTable& t, std::string_view exp, const Metrics& mtj, const Metrics& tmtj) {
  t[std::string(exp)]["mtj"] = mtj;
  t[std::string(exp)]["tmtj"] = tmtj;
}

const SubCheck& check(const ClaimCheck& c, const std::string& id) {
  for (const SubCheck& s : c.checks)
    if (s.id == id) return s;
  throw std::runtime_error("no sub-check " + id);
}

double number(const SubCheck& c, const std::string& name) {
  for (const ClaimNumber& n : c.numbers)
    if (n.name == name) return n.value;
  throw std::runtime_error("no number " + name + " in " + c.id);
}

namespace in = claim_inputs;

// ---- claim (a) -------------------------------------------------------------------------------

TEST(Claims, A_ReproducedWhenErrorsEnergyMatchAndTmtjFluctuatesMore) {
  MetricsTable t;
  put(t, in::kFixedNominal, metrics(2.0e-3, 160.0, 1000.0), metrics(2.2e-3, 165.0, 1500.0));
  const ClaimCheck c = check_claim_a(t);
  EXPECT_EQ(c.id, "a");
  EXPECT_NE(c.statement.find("almost the same"), std::string::npos);
  EXPECT_EQ(c.verdict, Verdict::reproduced) << c.summary;
  ASSERT_EQ(c.checks.size(), 3u);
  EXPECT_DOUBLE_EQ(number(check(c, "a1"), "ratio tmtj/mtj"), 1.1);
  EXPECT_DOUBLE_EQ(number(check(c, "a2"), "ratio tmtj/mtj"), 1.5);
  EXPECT_NEAR(number(check(c, "a3"), "|ratio - 1|"), 5.0 / 160.0, 1e-15);
}

TEST(Claims, A_NotReproducedWhenEveryPartFails) {
  MetricsTable t;
  // TMTJ error twice MTJ's, its torques smoother, its energy 50 % higher.
  put(t, in::kFixedNominal, metrics(2.0e-3, 100.0, 1000.0), metrics(4.0e-3, 150.0, 500.0));
  const ClaimCheck c = check_claim_a(t);
  EXPECT_EQ(c.verdict, Verdict::not_reproduced);
  for (const SubCheck& s : c.checks) EXPECT_EQ(s.outcome, CheckOutcome::failed) << s.id;
}

TEST(Claims, A_PartiallyNamesTheFailedSubCheck) {
  MetricsTable t;
  put(t, in::kFixedNominal, metrics(2.0e-3, 100.0, 1000.0), metrics(2.0e-3, 100.0, 900.0));
  const ClaimCheck c = check_claim_a(t);
  EXPECT_EQ(c.verdict, Verdict::partially);
  EXPECT_EQ(check(c, "a2").outcome, CheckOutcome::failed);
  EXPECT_NE(c.summary.find("a2"), std::string::npos) << c.summary;
  EXPECT_EQ(c.summary.find("a1"), std::string::npos) << c.summary;
}

TEST(Claims, A_DivergedRunFailsItsChecksWithANote) {
  MetricsTable t;
  Metrics diverged = metrics(2.0e-3, 100.0, 1200.0);
  diverged.diverged = true;
  diverged.diverged_time = 3.25;
  put(t, in::kFixedNominal, metrics(2.0e-3, 100.0, 1000.0), diverged);
  const ClaimCheck c = check_claim_a(t);
  EXPECT_EQ(c.verdict, Verdict::not_reproduced);
  EXPECT_NE(check(c, "a1").note.find("tmtj diverged at t = 3.25 s"), std::string::npos);
}

TEST(Claims, A_ThresholdEdgesAreInclusive) {
  namespace th = claim_thresholds;
  MetricsTable t;
  put(t, in::kFixedNominal, metrics(1.0, 100.0, 1000.0),
      metrics(th::kAlmostFactor, 100.0 * (1.0 + th::kEnergyRelativeTolerance / 2), 1001.0));
  EXPECT_EQ(check_claim_a(t).verdict, Verdict::reproduced);
}

// ---- claim (b) -------------------------------------------------------------------------------

MetricsTable claim_b_table(double tmtj_rms_after, double tmtj_max_after) {
  MetricsTable t;
  for (std::string_view exp :
       {in::kFixedDisturbanceConst, in::kFixedDisturbanceUniform, in::kFixedNoise})
    put(t, exp, metrics(3.0e-3, 100.0, 100.0, 0.05, 8.0e-3),
        metrics(tmtj_rms_after, 100.0, 100.0, 0.05, tmtj_max_after));
  return t;
}

TEST(Claims, B_ReproducedWhenBothKeepFallingComparably) {
  const ClaimCheck c = check_claim_b(claim_b_table(3.5e-3, 9.0e-3));
  EXPECT_EQ(c.verdict, Verdict::reproduced) << c.summary;
  EXPECT_EQ(c.checks.size(), 9u);
  EXPECT_EQ(c.experiments.size(), 3u);
}

TEST(Claims, B_NotReproducedWhenErrorsDoNotFallNorCompare) {
  MetricsTable t = claim_b_table(3.0e-2, 0.05);  // TMTJ's error stays at its worst
  for (auto& [exp, laws] : t) laws["mtj"].max_error_after = 0.05;
  const ClaimCheck c = check_claim_b(t);
  EXPECT_EQ(c.verdict, Verdict::not_reproduced) << c.summary;
  EXPECT_DOUBLE_EQ(number(check(c, "b3"), "max/min"), 10.0);
}

TEST(Claims, B_MissingExperimentIsNotEvaluatedAndMakesItPartial) {
  MetricsTable t = claim_b_table(3.5e-3, 9.0e-3);
  t.erase(std::string(in::kFixedNoise));
  const ClaimCheck c = check_claim_b(t);
  EXPECT_EQ(c.verdict, Verdict::partially);
  for (const char* id : {"b7", "b8", "b9"}) {
    EXPECT_EQ(check(c, id).outcome, CheckOutcome::not_evaluated);
    EXPECT_NE(check(c, id).note.find("fig11_5_fixed_noise missing"), std::string::npos);
    EXPECT_TRUE(check(c, id).numbers.empty());
  }
  EXPECT_NE(c.summary.find("not evaluated b7, b8, b9"), std::string::npos) << c.summary;
}

TEST(Claims, B_NonFiniteAfterTheTransientFails) {
  MetricsTable t = claim_b_table(3.5e-3, 9.0e-3);
  t[std::string(in::kFixedNoise)]["tmtj"].max_error_after = kNaN;
  const ClaimCheck c = check_claim_b(t);
  EXPECT_EQ(check(c, "b8").outcome, CheckOutcome::failed);
  EXPECT_NE(check(c, "b8").note.find("not finite"), std::string::npos);
}

// ---- claims (c), (d) --------------------------------------------------------------------------

TEST(Claims, C_TmtjBetterOrSimilarIsReproduced) {
  MetricsTable t;
  put(t, in::kMobileNominal, metrics(3.0e-3), metrics(1.5e-3));
  EXPECT_EQ(check_claim_c(t).verdict, Verdict::reproduced);
  put(t, in::kMobileNominal, metrics(3.0e-3), metrics(4.0e-3));
  EXPECT_EQ(check_claim_c(t).verdict, Verdict::reproduced);
}

TEST(Claims, C_TmtjClearlyWorseIsNotReproduced) {
  MetricsTable t;
  put(t, in::kMobileNominal, metrics(3.0e-3), metrics(6.0e-3));
  const ClaimCheck c = check_claim_c(t);
  EXPECT_EQ(c.verdict, Verdict::not_reproduced);
  EXPECT_DOUBLE_EQ(number(check(c, "c1"), "ratio tmtj/mtj"), 2.0);
}

TEST(Claims, D_RatioNearTwoIsReproducedAndReported) {
  MetricsTable t;
  put(t, in::kMobileIncreasingW, metrics(4.2e-2), metrics(2.0e-2));
  const ClaimCheck c = check_claim_d(t);
  EXPECT_EQ(c.verdict, Verdict::reproduced);
  EXPECT_DOUBLE_EQ(number(check(c, "d1"), "ratio mtj/tmtj"), 2.1);
  EXPECT_NE(check(c, "d1").criterion.find("1.6"), std::string::npos);
  EXPECT_NE(check(c, "d1").criterion.find("2.5"), std::string::npos);
}

TEST(Claims, D_RatioFarFromTwoIsNotReproduced) {
  MetricsTable t;
  put(t, in::kMobileIncreasingW, metrics(2.4e-2), metrics(2.0e-2));
  EXPECT_EQ(check_claim_d(t).verdict, Verdict::not_reproduced);
  put(t, in::kMobileIncreasingW, metrics(6.0e-2), metrics(2.0e-2));
  EXPECT_EQ(check_claim_d(t).verdict, Verdict::not_reproduced);
}

TEST(Claims, MissingExperimentsOrLawsAreNotEvaluated) {
  const std::vector<ClaimCheck> all = check_claims({});
  ASSERT_EQ(all.size(), 4u);
  const char* ids[] = {"a", "b", "c", "d"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].id, ids[i]);
    EXPECT_EQ(all[i].verdict, Verdict::not_evaluated) << all[i].id;
    EXPECT_EQ(all[i].summary, "not_evaluated");
  }
  MetricsTable t;
  t[std::string(in::kMobileIncreasingW)]["mtj"] = metrics(4.0e-2);
  const ClaimCheck d = check_claim_d(t);
  EXPECT_EQ(d.verdict, Verdict::not_evaluated);
  EXPECT_NE(d.checks[0].note.find("law tmtj missing"), std::string::npos) << d.checks[0].note;
}

TEST(Claims, CombineOutcomes) {
  const auto with = [](std::initializer_list<CheckOutcome> outcomes) {
    std::vector<SubCheck> v;
    for (CheckOutcome o : outcomes) {
      v.emplace_back();
      v.back().outcome = o;
    }
    return combine_outcomes(v);
  };
  using O = CheckOutcome;
  EXPECT_EQ(with({}), Verdict::not_evaluated);
  EXPECT_EQ(with({O::passed, O::passed}), Verdict::reproduced);
  EXPECT_EQ(with({O::passed, O::failed}), Verdict::partially);
  EXPECT_EQ(with({O::passed, O::not_evaluated}), Verdict::partially);
  EXPECT_EQ(with({O::failed, O::not_evaluated}), Verdict::not_reproduced);
  EXPECT_EQ(with({O::not_evaluated}), Verdict::not_evaluated);
}

// ---- real runs --------------------------------------------------------------------------------

LawSpec law(LawKind kind, Eigen::Index m) {
  LawSpec s;
  s.kind = kind;
  s.label = std::string(to_string(kind));
  s.kp = Eigen::VectorXd::Constant(m, 30.0).asDiagonal();
  s.kd = Eigen::VectorXd::Constant(m, 60.0).asDiagonal();
  s.e_max = Eigen::VectorXd::Ones(m);
  s.edot_max = Eigen::VectorXd::Constant(m, 10.0);
  if (m == 3) s.e_max(2) = 3.0, s.edot_max(2) = 30.0;
  return s;
}

/// The fixed-base arm of Fig. 11.3, shortened to 2 s ("after" = t >= 1 s).
Scenario planar_scenario() {
  Scenario s;
  s.id = "test_planar";
  s.title = "Planar arm, 2 s";
  s.source = "tests/planar.yaml";
  s.robot.kind = RobotSpec::Kind::planar_arm;
  s.q0 = Eigen::Vector2d(0.03, kPi / 2);
  s.qdot0 = Eigen::Vector2d(1.5, -1.0);
  s.trajectory.kind = TrajectorySpec::Kind::perturbed_circle;
  s.sim.duration = 2.0;
  s.sim.t_after = 1.0;
  s.laws = {law(LawKind::mtj, 2), law(LawKind::tmtj, 2)};
  return s;
}

/// The mobile base of Fig. 11.7 (a prismatic joint, an angle task axis), 1 s.
Scenario mobile_scenario() {
  Scenario s;
  s.id = "test_mobile";
  s.title = "Mobile base, 1 s";
  s.source = "tests/mobile.yaml";
  s.robot.kind = RobotSpec::Kind::mobile_arm;
  s.q0 = Eigen::Vector3d(1.03, -0.403599 + 0.03, kPi - 0.03);
  s.qdot0 = Eigen::Vector3d(0.5, -0.5, 0.5);
  s.trajectory.kind = TrajectorySpec::Kind::ellipse;
  s.sim.duration = 1.0;
  s.sim.t_after = 0.5;
  s.laws = {law(LawKind::mtj, 3), law(LawKind::tmtj, 3)};
  return s;
}

const ExperimentResult& planar_run() {
  static const ExperimentResult r = run_experiment(planar_scenario());
  return r;
}

const ExperimentResult& mobile_run() {
  static const ExperimentResult r = run_experiment(mobile_scenario());
  return r;
}

/// A fresh directory under the system's temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("tmtj-test-outputs-" + std::to_string(::getpid()) + "-" +
                                         info->test_suite_name() + "-" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    out.push_back(s.substr(start, end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// ---- CSV --------------------------------------------------------------------------------------

TEST(Csv, HeaderNamesEveryColumnWithItsUnit) {
  const ExperimentResult& r = planar_run();
  const std::string text = csv_text(r.runs[0].result.log, *r.model);
  const std::string header = text.substr(0, text.find('\n'));
  EXPECT_EQ(header,
            "t [s],q1 [rad],q2 [rad],qdot1 [rad/s],qdot2 [rad/s],qdot_meas1 [rad/s],"
            "qdot_meas2 [rad/s],x [m],y [m],x_des [m],y_des [m],e_x [m],e_y [m],e_norm [m],"
            "Q_cmd1 [N m],Q_cmd2 [N m],Q_a1 [N m],Q_a2 [N m],F_x [N],F_y [N],Kt_x [-],Kt_y [-],"
            "energy [J],status");
}

TEST(Csv, PrismaticJointsAndAngleAxesHaveTheirUnits) {
  const ExperimentResult& r = mobile_run();
  std::vector<std::string> headers;
  for (const CsvColumn& c : csv_columns(*r.model)) headers.push_back(c.header());
  for (const char* h : {"q1 [m]", "q2 [rad]", "qdot1 [m/s]", "qdot_meas1 [m/s]", "Q_cmd1 [N]",
                        "Q_a1 [N]", "Q_a3 [N m]", "theta [rad]", "theta_des [rad]", "e_theta [rad]",
                        "F_x [N]", "F_theta [N m]", "Kt_theta [-]"})
    EXPECT_NE(std::find(headers.begin(), headers.end(), h), headers.end()) << h;
}

/// Parses a CSV row back and checks every number equals the logged double exactly.
void expect_row_round_trips(const std::vector<std::string>& f, const SimLog& log, Eigen::Index k,
                            Eigen::Index position_dim) {
  std::vector<double> expected = {log.t(k)};
  const auto add = [&](const Eigen::MatrixXd& m) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) expected.push_back(m(i, k));
  };
  add(log.q), add(log.qdot), add(log.qdot_meas), add(log.x), add(log.x_des), add(log.e);
  expected.push_back(log.e.col(k).head(position_dim).norm());
  add(log.Q_cmd), add(log.Q_applied), add(log.F), add(log.Kt);
  expected.push_back(log.energy(k));
  ASSERT_EQ(f.size(), expected.size() + 1) << "row " << k;
  for (std::size_t c = 0; c < expected.size(); ++c) {
    double v = 0.0;
    const auto res = std::from_chars(f[c].data(), f[c].data() + f[c].size(), v);
    ASSERT_EQ(res.ec, std::errc()) << f[c];
    ASSERT_EQ(res.ptr, f[c].data() + f[c].size()) << f[c];
    ASSERT_EQ(std::memcmp(&v, &expected[c], sizeof v), 0)
        << "row " << k << " column " << c << ": " << f[c];
  }
  EXPECT_EQ(f.back(), to_string(static_cast<Status>(log.status[static_cast<std::size_t>(k)])));
}

TEST(Csv, RowsReadBackToTheLoggedNumbersExactly) {
  for (const ExperimentResult* r : {&planar_run(), &mobile_run()}) {
    for (const LawRun& run : r->runs) {
      const SimLog& log = run.result.log;
      std::vector<std::string> lines = split(csv_text(log, *r->model), '\n');
      ASSERT_EQ(lines.back(), "");  // ends with a newline
      lines.pop_back();
      ASSERT_EQ(static_cast<Eigen::Index>(lines.size()), log.samples + 1);
      const std::size_t columns = csv_columns(*r->model).size();
      for (Eigen::Index k = 0; k < log.samples; ++k) {
        const std::vector<std::string> f = split(lines[static_cast<std::size_t>(k + 1)], ',');
        ASSERT_EQ(f.size(), columns);
        expect_row_round_trips(f, log, k, r->model->position_dim());
      }
    }
  }
}

TEST(Csv, WritesOneFilePerLaw) {
  TempDir dir;
  const ExperimentResult& r = planar_run();
  write_experiment_csvs(dir.path(), r);
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"mtj.csv", "tmtj.csv"}));
  EXPECT_EQ(read(dir.path() / "tmtj.csv"), csv_text(r.runs[1].result.log, *r.model));
  EXPECT_EQ(csv_path(dir.path(), "mtj"), dir.path() / "mtj.csv");
}

TEST(Csv, UnwritableDirectoryThrowsNamingTheFile) {
  try {
    write_run_csv("/nonexistent-dir-tmtj", planar_run().runs[0], *planar_run().model);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-tmtj/mtj.csv"), std::string::npos);
  }
}

// ---- summary.json -----------------------------------------------------------------------------

TEST(SummaryJson, HasEveryFieldInOrder) {
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(planar_scenario()));
  const std::vector<ClaimCheck> claims = check_claims(metrics_table(exps));
  const std::string text = summary_json(exps, claims, "9.8.7").dump();
  const auto j = nlohmann::ordered_json::parse(text);

  std::vector<std::string> top;
  for (const auto& [key, value] : j.items()) top.push_back(key);
  EXPECT_EQ(top, (std::vector<std::string>{"tool", "experiments", "claims"}));
  EXPECT_EQ(j["tool"]["name"], "tmtj");
  EXPECT_EQ(j["tool"]["version"], "9.8.7");

  const auto& e = j["experiments"]["test_planar"];
  EXPECT_EQ(e["scenario"], "tests/planar.yaml");
  EXPECT_EQ(e["title"], "Planar arm, 2 s");
  EXPECT_EQ(e["seed"], 7);
  const std::vector<std::string> fields = {"rms_error",        "max_error",     "rms_error_after",
                                           "max_error_after",  "peak_torque",   "energy",
                                           "torque_variation", "mean_kt_after", "diverged",
                                           "diverged_time",    "samples"};
  for (const char* label : {"mtj", "tmtj"}) {
    const auto& m = e["laws"][label];
    std::vector<std::string> keys;
    for (const auto& [key, value] : m.items()) keys.push_back(key);
    EXPECT_EQ(keys, fields) << label;
    EXPECT_TRUE(m["rms_error"].is_number_float());
    EXPECT_TRUE(m["rms_error_after"].is_number_float());
    EXPECT_EQ(m["peak_torque"].size(), 2u);
    EXPECT_EQ(m["torque_variation"].size(), 2u);
    EXPECT_EQ(m["mean_kt_after"].size(), 2u);
    EXPECT_EQ(m["diverged"], false);
    EXPECT_TRUE(m["diverged_time"].is_null());
    EXPECT_EQ(m["samples"], 201);
  }
  EXPECT_EQ(e["laws"]["mtj"]["energy"].get<double>(), exps[0].runs[0].metrics.energy);

  for (const char* id : {"a", "b", "c", "d"}) {
    const auto& c = j["claims"][id];
    EXPECT_EQ(c["verdict"], "not_evaluated") << id;  // no paper experiment in this set
    EXPECT_TRUE(c["statement"].is_string());
    EXPECT_TRUE(c["checks"].is_array());
  }
}

TEST(SummaryJson, ClaimsCarryTheirNumbers) {
  MetricsTable t;
  put(t, in::kMobileIncreasingW, metrics(4.2e-2), metrics(2.0e-2));
  const auto j = claims_json({check_claim_d(t)});
  const auto& d1 = j["d"]["checks"][0];
  EXPECT_EQ(j["d"]["verdict"], "reproduced");
  EXPECT_EQ(d1["id"], "d1");
  EXPECT_EQ(d1["outcome"], "passed");
  EXPECT_DOUBLE_EQ(d1["numbers"]["ratio mtj/tmtj"]["value"].get<double>(), 2.1);
  EXPECT_EQ(d1["numbers"]["rms_error_after[mtj]"]["unit"], "m");
}

TEST(SummaryJson, NonFiniteNumbersBecomeNull) {
  EXPECT_TRUE(json_number(kNaN).is_null());
  EXPECT_TRUE(json_number(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_EQ(json_number(1.5), 1.5);
  Metrics m = metrics(kNaN);
  m.mean_kt_after = Eigen::Vector2d(kNaN, 0.5);
  m.diverged = true;
  m.diverged_time = 1.25;
  const auto j = nlohmann::json::parse(metrics_json(m).dump());
  EXPECT_TRUE(j["rms_error_after"].is_null());
  EXPECT_TRUE(j["mean_kt_after"][0].is_null());
  EXPECT_EQ(j["mean_kt_after"][1], 0.5);
  EXPECT_EQ(j["diverged"], true);
  EXPECT_EQ(j["diverged_time"], 1.25);
}

TEST(SummaryJson, RunWithoutSamplesAfterTheTransientWritesNull) {
  Scenario s = planar_scenario();
  s.sim.t_after = 5.0;  // beyond the 2 s run
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(s));
  TempDir dir;
  write_summary_json(dir.path() / "summary.json", exps, check_claims(metrics_table(exps)), "0");
  const auto j = nlohmann::json::parse(read(dir.path() / "summary.json"));
  EXPECT_TRUE(j["experiments"]["test_planar"]["laws"]["tmtj"]["rms_error_after"].is_null());
  EXPECT_TRUE(j["experiments"]["test_planar"]["laws"]["tmtj"]["mean_kt_after"][0].is_null());
}

// ---- figures ----------------------------------------------------------------------------------

bool is_png(const fs::path& f) {
  const std::string s = read(f);
  return s.size() > 8 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

bool is_svg(const fs::path& f) {
  const std::string s = read(f);
  return s.rfind("<?xml", 0) == 0 && s.find("<svg") != std::string::npos &&
         s.find("</svg>") != std::string::npos;
}

TEST(Plot, ExperimentFiguresArePngAndSvg) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  for (const ExperimentResult* r : {&planar_run(), &mobile_run()}) {
    TempDir dir;
    const std::vector<fs::path> files = plot_experiment(*r, dir.path());
    EXPECT_EQ(files.size(), 4u);
    // Only the figures are left: the script and gnuplot's log are removed.
    EXPECT_EQ(entries(dir.path()),
              (std::vector<std::string>{"figure.png", "figure.svg", "kt.png", "kt.svg"}));
    EXPECT_TRUE(is_png(dir.path() / "figure.png"));
    EXPECT_TRUE(is_png(dir.path() / "kt.png"));
    EXPECT_TRUE(is_svg(dir.path() / "figure.svg"));
    EXPECT_TRUE(is_svg(dir.path() / "kt.svg"));
  }
}

// The heading shares its line with the key only when both fit on it, so that the key never
// covers the heading (a 7-joint arm's key fills the panel's width, and took two rows over it).
TEST(Plot, HeadingGoesAboveAKeyItCannotShareALineWith) {
  const std::string fits = plot_script(planar_run(), "/tmp/x");
  EXPECT_NE(fits.find("\"a) MTJ: applied joint torques\" at graph 0, graph 1 left offset 0, char 0.9 "),
            std::string::npos);
  // One unit on the axis: the entries leave it to the axis label.
  EXPECT_NE(fits.find("title \"Q_{a,1}\" with"), std::string::npos);
  EXPECT_NE(fits.find("title \"e_{x}\" with"), std::string::npos);

  Scenario sc = planar_scenario();
  sc.sim.duration = 0.1;
  sc.sim.t_after = 0.05;
  sc.laws = {law(LawKind::tj, 2)};
  sc.laws[0].label = "tj_with_a_label_long_enough_to_leave_no_room_for_the_key_beside_it";
  const std::string above = plot_script(run_experiment(sc), "/tmp/x");
  const std::string heading = "(TJ): applied joint torques\" at graph 0, graph 1 left offset 0, char ";
  const std::size_t at = above.find(heading);
  ASSERT_NE(at, std::string::npos) << above.substr(0, 2000);
  EXPECT_GT(std::stod(above.substr(at + heading.size())), 1.5);  // one key row below it
}

TEST(Plot, ScriptHasOneRowPerLawAndUnits) {
  const std::string s = plot_script(mobile_run(), "/tmp/x");
  EXPECT_NE(s.find("a) MTJ: applied joint torques"), std::string::npos);
  EXPECT_NE(s.find("b) TMTJ: end-effector errors"), std::string::npos);
  // The mobile arm's axis holds two units (a prismatic base), so each entry names its own.
  EXPECT_NE(s.find("Q_{a,1} [N]"), std::string::npos);
  EXPECT_NE(s.find("Q_{a,2} [N m]"), std::string::npos);
  EXPECT_NE(s.find("e_{θ} [rad]"), std::string::npos);
  EXPECT_NE(s.find("axes x1y2"), std::string::npos);  // e_theta on the right axis
  EXPECT_NE(s.find("set xlabel 't [s]'"), std::string::npos);
  EXPECT_NE(s.find("font 'sans,11'"), std::string::npos);
  EXPECT_NE(s.find("lw 1.5"), std::string::npos);
}

TEST(Plot, TjOnlyExperimentHasNoKtFigure) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  Scenario s = planar_scenario();
  s.laws = {law(LawKind::tj, 2)};
  s.laws[0].label = "tj";
  const ExperimentResult r = run_experiment(s);
  EXPECT_FALSE(has_kt_figure(r));
  TempDir dir;
  EXPECT_EQ(plot_experiment(r, dir.path()).size(), 2u);
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"figure.png", "figure.svg"}));
}

TEST(Plot, MissingGnuplotIsAClearErrorAndLeavesNothing) {
  EXPECT_FALSE(gnuplot_available("/nonexistent/gnuplot"));
  TempDir dir;
  PlotOptions o;
  o.gnuplot = "/nonexistent/gnuplot";
  try {
    plot_experiment(planar_run(), dir.path(), o);
    FAIL() << "expected PlotError";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(Plot, DesignDiagram) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot is not installed";
  TempDir dir;
  const auto files = plot_design_curve(design_curve(1.5, 1.5), 1.5, 1.5, dir.path());
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"design.png", "design.svg"}));
  EXPECT_EQ(files.size(), 2u);
  EXPECT_TRUE(is_png(dir.path() / "design.png"));
  EXPECT_TRUE(is_svg(dir.path() / "design.svg"));
}

// ---- report -----------------------------------------------------------------------------------

std::string si(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

TEST(Report, MarkdownHasTheExperimentItsNumbersAndTheClaims) {
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(planar_scenario()));
  const auto claims = check_claims(metrics_table(exps));
  const std::string md = report_markdown(exps, claims, "1.2.3");
  EXPECT_NE(md.find("tmtj 1.2.3"), std::string::npos);
  EXPECT_NE(md.find("## `test_planar`: Planar arm, 2 s"), std::string::npos);
  EXPECT_NE(md.find("`tests/planar.yaml`"), std::string::npos);
  EXPECT_NE(md.find("seed `7`"), std::string::npos);
  const Metrics& m = exps[0].runs[1].metrics;
  for (double v : {m.rms_error, m.max_error, m.rms_error_after, m.max_error_after, m.energy,
                   m.peak_torque(0), m.peak_torque(1), m.torque_variation(1), m.mean_kt_after(0)})
    EXPECT_NE(md.find(si(v)), std::string::npos) << si(v);
  EXPECT_NE(md.find("RMS error, t ≥ 1 s [m]"), std::string::npos);
  EXPECT_NE(md.find("(test_planar/figure.svg)"), std::string::npos);
  EXPECT_NE(md.find("(test_planar/kt.svg)"), std::string::npos);
  EXPECT_NE(md.find("## The chapter's claims"), std::string::npos);
  EXPECT_NE(md.find("not evaluated"), std::string::npos);
  EXPECT_NE(md.find("(docs/interpretations.md)"), std::string::npos);
  EXPECT_EQ(md, report_markdown(exps, claims, "1.2.3"));  // reproducible
}

TEST(Report, ClaimsShowVerdictAndNumbers) {
  MetricsTable t;
  put(t, in::kMobileIncreasingW, metrics(4.2e-2), metrics(2.0e-2));
  const std::string md = report_markdown({}, {check_claim_d(t)}, "0");
  EXPECT_NE(md.find("(d) Fig. 11.8: **reproduced**"), std::string::npos);
  EXPECT_NE(md.find("ratio mtj/tmtj = 2.1"), std::string::npos);
  EXPECT_NE(md.find("almost twice those of"), std::string::npos);
}

TEST(Report, WithoutFiguresNoImageIsReferenced) {
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(planar_scenario()));
  ReportOptions o;
  o.figures = false;
  o.interpretations_link = "../docs/interpretations.md";
  o.command = "tmtj reproduce --out x";
  const std::string md = report_markdown(exps, {}, "0", o);
  EXPECT_EQ(md.find(".svg"), std::string::npos);
  EXPECT_NE(md.find("../docs/interpretations.md"), std::string::npos);
  EXPECT_NE(md.find("`tmtj reproduce --out x`"), std::string::npos);
}

TEST(Report, HtmlIsSelfContainedWithInlineFigures) {
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(planar_scenario()));
  const auto claims = check_claims(metrics_table(exps));
  const std::string html = report_html(exps, claims, "1.2.3");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"test_planar/figure.svg\""), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find(si(exps[0].runs[0].metrics.rms_error)), std::string::npos);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  TempDir dir;
  write_report(dir.path(), exps, claims, "1.2.3");
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"index.html", "report.md"}));
  EXPECT_EQ(read(dir.path() / "index.html"), html);
}

// ---- StagedDirectory --------------------------------------------------------------------------

void touch(const fs::path& f, const std::string& text = "x") { std::ofstream(f) << text; }

TEST(StagedDirectory, UncommittedLeavesNothing) {
  TempDir base;
  const fs::path final_dir = base.path() / "deep" / "er" / "out";
  {
    StagedDirectory out(final_dir);
    EXPECT_TRUE(fs::is_directory(out.staging()));
    EXPECT_EQ(out.staging().parent_path(), final_dir.parent_path());
    EXPECT_EQ(out.staging().filename().string().rfind("out.tmp-", 0), 0u);
    fs::create_directories(out.staging() / "sub");
    touch(out.staging() / "sub" / "a.csv");
  }
  EXPECT_FALSE(fs::exists(final_dir));
  EXPECT_TRUE(entries(base.path()).empty());  // the parents it created are gone too
}

TEST(StagedDirectory, FailedRunLeavesNothing) {
  TempDir base;
  const fs::path final_dir = base.path() / "out";
  try {
    StagedDirectory out(final_dir);
    touch(out.staging() / "summary.json");
    throw std::runtime_error("refused");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(entries(base.path()).empty());
}

TEST(StagedDirectory, CommitMovesTheFilesIntoPlace) {
  TempDir base;
  const fs::path final_dir = base.path() / "out";
  {
    StagedDirectory out(final_dir);
    touch(out.staging() / "summary.json", "{}");
    out.commit();
    EXPECT_TRUE(out.committed());
    EXPECT_THROW(out.commit(), std::logic_error);
  }
  EXPECT_EQ(entries(final_dir), (std::vector<std::string>{"summary.json"}));
  EXPECT_EQ(read(final_dir / "summary.json"), "{}");
  EXPECT_EQ(entries(base.path()), (std::vector<std::string>{"out"}));
}

TEST(StagedDirectory, CommitReplacesAnExistingDirectory) {
  TempDir base;
  const fs::path final_dir = base.path() / "out";
  fs::create_directories(final_dir / "old_sub");
  touch(final_dir / "old.txt");
  {
    StagedDirectory out(base.path() / "out/");  // a trailing separator names the same dir
    EXPECT_EQ(out.final_dir(), fs::absolute(final_dir));
    touch(out.staging() / "new.txt");
    EXPECT_TRUE(fs::exists(final_dir / "old.txt"));  // untouched until commit
    out.commit();
  }
  EXPECT_EQ(entries(final_dir), (std::vector<std::string>{"new.txt"}));
  EXPECT_EQ(entries(base.path()), (std::vector<std::string>{"out"}));  // no .old-* left
}

TEST(StagedDirectory, RefusesAFinalPathThatIsAFile) {
  TempDir base;
  touch(base.path() / "out", "keep me");
  EXPECT_THROW(StagedDirectory(base.path() / "out"), std::runtime_error);
  EXPECT_EQ(read(base.path() / "out"), "keep me");
  EXPECT_EQ(entries(base.path()), (std::vector<std::string>{"out"}));
  EXPECT_THROW(StagedDirectory("/"), std::invalid_argument);
}

// ---- all outputs together ---------------------------------------------------------------------

TEST(Outputs, FullSetInAStagedDirectory) {
  TempDir base;
  const fs::path final_dir = base.path() / "results";
  std::vector<ExperimentResult> exps;
  exps.push_back(run_experiment(planar_scenario()));
  exps.push_back(run_experiment(mobile_scenario()));
  const bool plots = gnuplot_available();
  {
    StagedDirectory out(final_dir);
    for (const ExperimentResult& e : exps) {
      const fs::path dir = out.staging() / e.scenario.id;
      fs::create_directories(dir);
      write_experiment_csvs(dir, e);
      if (plots) plot_experiment(e, dir);
    }
    const auto claims = check_claims(metrics_table(exps));
    write_summary_json(out.staging() / "summary.json", exps, claims, "0.1.0");
    ReportOptions o;
    o.figures = plots;
    write_report(out.staging(), exps, claims, "0.1.0", o);
    out.commit();
  }
  EXPECT_EQ(entries(final_dir), (std::vector<std::string>{"index.html", "report.md", "summary.json",
                                                          "test_mobile", "test_planar"}));
  std::vector<std::string> expected = {"mtj.csv", "tmtj.csv"};
  if (plots) expected = {"figure.png", "figure.svg", "kt.png", "kt.svg", "mtj.csv", "tmtj.csv"};
  EXPECT_EQ(entries(final_dir / "test_mobile"), expected);
}

}  // namespace
