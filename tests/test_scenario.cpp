// Scenario files: the paper scenarios, the loader's error reports, pi expressions, defaults,
// and the generated schema documentation.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tmtj/io/experiment.hpp"
#include "tmtj/io/scenario.hpp"
#include "tmtj/io/scenario_schema.hpp"

namespace fs = std::filesystem;
using namespace tmtj;

namespace {

const fs::path kSource = TMTJ_SOURCE_DIR;
constexpr double kPi = std::numbers::pi;

fs::path paper(const std::string& id) { return kSource / "scenarios" / "paper" / (id + ".yaml"); }

const std::vector<std::string> kPaperIds = {
    "fig11_3_fixed_nominal",          "fig11_4_fixed_disturbance_const",
    "fig11_4_fixed_disturbance_uniform", "fig11_5_fixed_noise",
    "fig11_7_mobile_nominal",         "fig11_8_mobile_increasing_w",
    "ext_fixed_gravity"};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

Eigen::MatrixXd diag(std::initializer_list<double> d) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(d.size()));
  Eigen::Index i = 0;
  for (double x : d) v(i++) = x;
  return v.asDiagonal();
}

Eigen::VectorXd vec(std::initializer_list<double> d) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(d.size()));
  Eigen::Index i = 0;
  for (double x : d) v(i++) = x;
  return v;
}

/// A valid planar scenario; tests splice one line into it.
const std::string kMinimal =
    "robot: {kind: planar_arm}\n"
    "initial: {q: [0.03, 1.5]}\n"
    "laws: [{kind: tj, kp: [30, 30], kd: [60, 60]}]\n";

}  // namespace

// ---------------------------------------------------------------------------------------------
// The paper scenarios

class PaperScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperScenario, LoadsAndRunsAllFourLaws) {
  const Scenario sc = load_scenario(paper(GetParam()));
  EXPECT_EQ(sc.id, GetParam());
  EXPECT_FALSE(sc.title.empty());
  EXPECT_EQ(sc.source, paper(GetParam()));
  ASSERT_EQ(sc.laws.size(), 4u);
  EXPECT_EQ(sc.laws[0].label, "tj");
  EXPECT_EQ(sc.laws[1].label, "mtj");
  EXPECT_EQ(sc.laws[2].label, "tmtj");
  EXPECT_EQ(sc.laws[3].label, "mb");
  EXPECT_EQ(sc.sim.seed, 7u);
  EXPECT_DOUBLE_EQ(sc.sim.dt, 0.01);
  EXPECT_DOUBLE_EQ(sc.sim.duration, 20.0);
  EXPECT_EQ(sc.sim.substeps, 1);
  EXPECT_DOUBLE_EQ(sc.sim.t_after, 5.0);

  const ExperimentResult r = run_experiment(sc);
  ASSERT_EQ(r.runs.size(), 4u);
  for (const LawRun& run : r.runs) {
    SCOPED_TRACE(run.spec.label);
    EXPECT_FALSE(run.result.diverged) << to_string(run.result.reason);
    EXPECT_EQ(run.metrics.samples, 2001);
    EXPECT_TRUE(std::isfinite(run.metrics.rms_error));
    EXPECT_TRUE(std::isfinite(run.metrics.rms_error_after));
    EXPECT_TRUE(std::isfinite(run.metrics.max_error));
    EXPECT_TRUE(std::isfinite(run.metrics.max_error_after));
    EXPECT_TRUE(std::isfinite(run.metrics.energy));
    EXPECT_TRUE(run.metrics.peak_torque.allFinite());
  }
}

TEST_P(PaperScenario, HasTheInterpretationsValues) {
  const Scenario sc = load_scenario(paper(GetParam()));
  const bool mobile = GetParam().find("mobile") != std::string::npos;
  const LawSpec& tj = sc.laws[0];
  const LawSpec& mtj = sc.laws[1];
  const LawSpec& tmtj = sc.laws[2];
  const LawSpec& mb = sc.laws[3];
  EXPECT_EQ(tj.kind, LawKind::tj);
  EXPECT_EQ(mtj.kind, LawKind::mtj);
  EXPECT_EQ(tmtj.kind, LawKind::tmtj);
  EXPECT_EQ(mb.kind, LawKind::mb);
  EXPECT_DOUBLE_EQ(tmtj.r, 1.5);
  EXPECT_DOUBLE_EQ(tmtj.s, 1.5);
  EXPECT_TRUE(tmtj.filter);
  EXPECT_DOUBLE_EQ(tmtj.cutoff_hz, 5.0);
  EXPECT_EQ(mb.form, MbLaw<>::Form::task_space);
  const PlanarArmParams& arm = mobile ? sc.robot.mobile.arm : sc.robot.planar;
  EXPECT_DOUBLE_EQ(arm.m1, 4.0);
  EXPECT_DOUBLE_EQ(arm.I1, 0.333);
  EXPECT_DOUBLE_EQ(arm.m2, 3.0);
  EXPECT_DOUBLE_EQ(arm.I2, 0.30);
  EXPECT_DOUBLE_EQ(arm.l1, 1.0);
  EXPECT_DOUBLE_EQ(arm.l2, 1.0);
  EXPECT_DOUBLE_EQ(arm.lc1, 0.5);
  EXPECT_DOUBLE_EQ(arm.lc2, 0.5);

  if (!mobile) {
    EXPECT_EQ(sc.robot.kind, RobotSpec::Kind::planar_arm);
    EXPECT_TRUE(sc.q0.isApprox(vec({0.03, kPi / 2})));
    EXPECT_TRUE(sc.qdot0.isApprox(vec({1.5, -1.0})));
    for (const LawSpec* l : {&tj, &mtj, &tmtj, &mb}) {
      EXPECT_EQ(l->kp, diag({30, 30}));
      EXPECT_EQ(l->kd, diag({60, 60}));
    }
    EXPECT_EQ(mtj.e_max, vec({1, 1}));
    EXPECT_EQ(mtj.edot_max, vec({10, 10}));
    EXPECT_EQ(sc.trajectory.kind, TrajectorySpec::Kind::perturbed_circle);
    EXPECT_DOUBLE_EQ(sc.trajectory.circle.radius, std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(sc.trajectory.circle.phase0, kPi / 4);
    EXPECT_DOUBLE_EQ(sc.trajectory.circle.ripple, 0.1);
    EXPECT_DOUBLE_EQ(sc.trajectory.circle.harmonic, 5.0);
    EXPECT_EQ(sc.trajectory.phase.kind, PhaseParams::Kind::constant);
    EXPECT_DOUBLE_EQ(sc.trajectory.phase.w, 1.0);
  } else {
    EXPECT_EQ(sc.robot.kind, RobotSpec::Kind::mobile_arm);
    EXPECT_DOUBLE_EQ(sc.robot.mobile.m_base, 5.0);
    EXPECT_TRUE(sc.robot.mobile.gravity.isZero());
    EXPECT_TRUE(sc.q0.isApprox(vec({1.0 + 0.03, -0.403599 + 0.03, kPi - 0.03})));
    EXPECT_TRUE(sc.qdot0.isApprox(vec({0.5, -0.5, 0.5})));
    for (const LawSpec* l : {&tj, &mtj, &tmtj, &mb}) {
      EXPECT_EQ(l->kp, diag({30, 30, 30}));
      EXPECT_EQ(l->kd, diag({60, 60, 60}));
    }
    EXPECT_EQ(mtj.e_max, vec({1, 1, 3}));
    EXPECT_EQ(mtj.edot_max, vec({10, 10, 30}));
    EXPECT_EQ(sc.trajectory.kind, TrajectorySpec::Kind::ellipse);
    EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.ax, 1.0);
    EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.ay, 0.1);
    EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.a_theta, 0.12);
    EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.theta0, 5 * kPi / 6);
    EXPECT_TRUE(sc.trajectory.ellipse.centre.isZero());
  }

  const ActuatorDisturbance& d = sc.sim.disturbance;
  const SensorNoise& n = sc.sim.noise;
  const PhaseParams& ph = sc.trajectory.phase;
  const std::string& id = GetParam();
  if (id == "fig11_4_fixed_disturbance_const") {
    EXPECT_EQ(d.kind, ActuatorDisturbance::Kind::constant);
    EXPECT_DOUBLE_EQ(d.amplitude, 0.2);
    EXPECT_DOUBLE_EQ(d.constant, 1.0);
  } else if (id == "fig11_4_fixed_disturbance_uniform") {
    EXPECT_EQ(d.kind, ActuatorDisturbance::Kind::uniform);
    EXPECT_DOUBLE_EQ(d.amplitude, 0.2);
  } else {
    EXPECT_EQ(d.kind, ActuatorDisturbance::Kind::none);
  }
  EXPECT_DOUBLE_EQ(n.qdot_relative, id == "fig11_5_fixed_noise" ? 0.01 : 0.0);
  EXPECT_DOUBLE_EQ(n.q_absolute, 0.0);
  if (id == "fig11_8_mobile_increasing_w") {
    EXPECT_EQ(ph.kind, PhaseParams::Kind::rising);
    EXPECT_DOUBLE_EQ(ph.w, 1.0);
    EXPECT_DOUBLE_EQ(ph.w_final, 3.0);
    EXPECT_DOUBLE_EQ(ph.tau, 1.0);
    EXPECT_EQ(ph.reading, PhaseParams::Reading::integrated);
  } else {
    EXPECT_EQ(ph.kind, PhaseParams::Kind::constant);
    EXPECT_DOUBLE_EQ(ph.w, 1.0);
  }
  if (id == "ext_fixed_gravity") {
    EXPECT_EQ(sc.robot.planar.gravity, Eigen::Vector2d(0, -9.81));
  } else if (!mobile) {
    EXPECT_TRUE(sc.robot.planar.gravity.isZero());
  }
  EXPECT_EQ(sc.sim.saturation.limit.size(), 0);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperScenario, ::testing::ValuesIn(kPaperIds),
                         [](const auto& p) { return p.param; });

TEST(PaperScenarios, DirectoryHoldsExactlyTheSevenExperiments) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(kSource / "scenarios" / "paper"))
    if (e.path().extension() == ".yaml") found.push_back(e.path().stem().string());
  std::sort(found.begin(), found.end());
  std::vector<std::string> want = kPaperIds;
  std::sort(want.begin(), want.end());
  EXPECT_EQ(found, want);
}

TEST(PaperScenarios, EachStartsWithAFigureComment) {
  for (const std::string& id : kPaperIds) {
    const std::string text = read_file(paper(id));
    EXPECT_EQ(text.rfind("# ", 0), 0u) << id;
    const std::string first = text.substr(0, text.find('\n'));
    EXPECT_TRUE(first.find("Fig 11.") != std::string::npos ||
                first.find("not the chapter") != std::string::npos)
        << id << ": " << first;
    EXPECT_NE(text.find("# Varies:"), std::string::npos) << id;
  }
}

// ---------------------------------------------------------------------------------------------
// Malformed scenarios: each reports the exact place, key and problem.

struct BadCase {
  const char* name;
  std::string text;
  int line;
  int column;
  std::string key;
  std::string fragment;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

/// The line of `text` at `line` with a caret under `column`, for failure messages.
std::string caret(const std::string& text, int line, int column) {
  std::istringstream in(text);
  std::string l;
  for (int i = 0; i < line && std::getline(in, l); ++i) {
  }
  if (line < 1 || column < 1) return "(no position)";
  return "\n  " + l + "\n  " + std::string(static_cast<std::size_t>(column - 1), ' ') + "^";
}

class Malformed : public ::testing::TestWithParam<BadCase> {};

TEST_P(Malformed, ReportsPlaceKeyAndProblem) {
  const BadCase& c = GetParam();
  try {
    (void)parse_scenario(c.text, "bad.yaml");
    FAIL() << "loaded:\n" << c.text;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_TRUE(e.line() == c.line && e.column() == c.column)
        << e.what() << "\nreported:" << caret(c.text, e.line(), e.column())
        << "\nexpected " << c.line << ":" << c.column << caret(c.text, c.line, c.column);
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(e.message().find(c.fragment), std::string::npos)
        << "message: " << e.message() << "\nwanted: " << c.fragment;
    // what() is the full one-line report.
    std::string head = "bad.yaml";
    if (c.line > 0) head += ":" + std::to_string(c.line) + ":" + std::to_string(c.column);
    EXPECT_EQ(std::string(e.what()).rfind(head + ": ", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

const std::string R = "robot: {kind: planar_arm}\n";
const std::string I = "initial: {q: [0.03, 1.5]}\n";
const std::string L = "laws: [{kind: tj, kp: [30, 30], kd: [60, 60]}]\n";
const std::string M = "robot: {kind: mobile_arm}\n";

INSTANTIATE_TEST_SUITE_P(
    Loader, Malformed,
    ::testing::Values(
        BadCase{"UnknownKeySuggests", R + I + L + "sim: {dtt: 0.01}\n", 4, 7, "sim.dtt",
                "unknown key 'dtt' (did you mean 'dt'?)"},
        BadCase{"UnknownTopKey", "robt: {kind: planar_arm}\n" + I + L, 1, 1, "robt",
                "unknown key 'robt' (did you mean 'robot'?)"},
        BadCase{"UnknownKeyListsChoices", R + I + L + "sim: {zzzzzz: 1}\n", 4, 7, "sim.zzzzzz",
                "expected one of: dt, duration, substeps"},
        BadCase{"UnknownLawKey", R + I + "laws:\n  - {kind: tj, kp: [30, 30], kdd: [60, 60]}\n",
                4, 30, "laws[0].kdd", "unknown key 'kdd' (did you mean 'kd'?)"},
        BadCase{"StringForNumber", R + I + L + "sim: {dt: abc}\n", 4, 11, "sim.dt",
                "value 'abc' is not a number"},
        BadCase{"QuotedNumber", R + I + L + "sim: {dt: \"0.01\"}\n", 4, 11, "sim.dt",
                "value \"0.01\" is a quoted string: expected a number (remove the quotes)"},
        BadCase{"ListForNumber", R + I + L + "sim: {dt: [0.01]}\n", 4, 11, "sim.dt",
                "expected a number, got a list"},
        BadCase{"ScalarForList", R + "initial: {q: 0.03}\n" + L, 2, 14, "initial.q",
                "expected a list of numbers (n = 2, one per joint of planar_arm), got '0.03'"},
        BadCase{"ListForMap", R + I + L + "sim: [1, 2]\n", 4, 6, "sim",
                "expected a map of keys, got a list"},
        BadCase{"NaN", R + I + L + "sim: {duration: .nan}\n", 4, 17, "sim.duration",
                "value .nan is not a finite number"},
        BadCase{"Inf", R + I + L + "sim:\n  divergence_error: .inf\n", 5, 21,
                "sim.divergence_error", "value .inf is not a finite number"},
        BadCase{"NegativeInfInVector", R + "initial: {q: [0.03, -.inf]}\n" + L, 2, 21,
                "initial.q", "value -.inf is not a finite number"},
        BadCase{"OutOfRange", R + I + L + "sim: {dt: -0.01}\n", 4, 11, "sim.dt",
                "value -0.01 out of range: must be > 0"},
        BadCase{"ClosedRange", R + I + L + "sim:\n  disturbance: {kind: constant, constant: 2}\n",
                5, 43, "sim.disturbance.constant", "value 2 out of range: must be in [-1, 1]"},
        BadCase{"PlanarQLength", R + "initial: {q: [0.03]}\n" + L, 2, 14, "initial.q",
                "value [0.03] has 1 entry: expected n = 2, one per joint of planar_arm"},
        BadCase{"MobileQLength",
                M + I + "laws: [{kind: tj, kp: [30, 30, 30], kd: [60, 60, 60]}]\n", 2, 14,
                "initial.q", "value [0.03, 1.5] has 2 entries: expected n = 3, one per joint of "
                             "mobile_arm"},
        BadCase{"GainDiagonalOutOfRange",
                R + I + "laws:\n  - {kind: tj, kp: [30, -1], kd: [60, 60]}\n", 4, 25,
                "laws[0].kp",
                "value [30, -1] out of range: every diagonal entry must be > 0 (entry 1 is -1)"},
        BadCase{"GainWrongSize", R + I + "laws:\n  - {kind: tj, kp: [30, 30, 30], kd: [60, 60]}\n",
                4, 20, "laws[0].kp", "value [30, 30, 30] has 3 entries: expected a list of 2"},
        BadCase{"GainMatrixNotSymmetric",
                R + I + "laws:\n  - {kind: tj, kp: [[30, 1], [0, 30]], kd: [60, 60]}\n", 4, 20,
                "laws[0].kp", "is not symmetric (entry [0][1] = 1, entry [1][0] = 0)"},
        BadCase{"GainMatrixNotPositiveDefinite",
                R + I + "laws:\n  - {kind: tj, kp: [30, 30], kd: [[1, 2], [2, 1]]}\n", 4, 34,
                "laws[0].kd", "value [[1, 2], [2, 1]] is not positive definite"},
        BadCase{"GainRaggedMatrix",
                R + I + "laws:\n  - {kind: tj, kp: [[30, 0], [0]], kd: [60, 60]}\n", 4, 30,
                "laws[0].kp", "row 1 is [0], expected a row of 2 numbers"},
        BadCase{"MobileEmaxLength",
                M + "initial: {q: [1, 0, 3]}\n"
                    "laws:\n  - {kind: mtj, kp: [30, 30, 30], kd: [60, 60, 60], e_max: [1, 1],\n"
                    "     edot_max: [10, 10, 30]}\n",
                4, 60, "laws[0].e_max", "value [1, 1] has 2 entries: expected m = 3"},
        BadCase{"DuplicateLabels",
                R + I + "laws:\n  - {kind: tj, kp: [30, 30], kd: [60, 60]}\n"
                        "  - {kind: tj, kp: [31, 31], kd: [60, 60]}\n",
                5, 5, "laws[1].label", "duplicate label 'tj' (also laws[0], line 4)"},
        BadCase{"DuplicateExplicitLabels",
                R + I + "laws:\n  - {kind: tj, label: a, kp: [30, 30], kd: [60, 60]}\n"
                        "  - {kind: mb, label: a, kp: [30, 30], kd: [60, 60]}\n",
                5, 23, "laws[1].label", "duplicate label 'a'"},
        BadCase{"EmptyLaws", R + I + "laws: []\n", 3, 7, "laws",
                "the list is empty: expected at least one law"},
        BadCase{"LawsNotAList", R + I + "laws: {kind: tj}\n", 3, 7, "laws",
                "expected a list of laws"},
        BadCase{"LawNotAMap", R + I + "laws: [tj]\n", 3, 8, "laws[0]", "expected a law"},
        BadCase{"UnknownLawKind", R + I + "laws:\n  - {kind: lqr, kp: [30, 30], kd: [60, 60]}\n",
                4, 12, "laws[0].kind", "unknown value 'lqr': expected one of tj, mtj, tmtj, mb"},
        BadCase{"LawKindTypoSuggests",
                R + I + "laws:\n  - {kind: tmjt, kp: [30, 30], kd: [60, 60]}\n", 4, 12,
                "laws[0].kind", "did you mean 'tmtj'?"},
        BadCase{"MissingRequiredGain", R + I + "laws:\n  - {kind: tj, kp: [30, 30]}\n", 4, 5,
                "laws[0].kd", "missing required key 'kd'"},
        BadCase{"MissingMtjThreshold",
                R + I + "laws:\n  - {kind: mtj, kp: [30, 30], kd: [60, 60], e_max: [1, 1]}\n", 4,
                5, "laws[0].edot_max", "missing required key 'edot_max'"},
        BadCase{"MissingRobot", I + L, 1, 1, "robot", "missing required key 'robot'"},
        BadCase{"MissingRobotKind", "robot: {planar: {m1: 4}}\n" + I + L, 1, 8, "robot.kind",
                "missing required key 'kind' (one of planar_arm, mobile_arm, mjcf)"},
        BadCase{"MissingLaws", R + I, 1, 1, "laws", "missing required key 'laws'"},
        BadCase{"KeyForOtherKind",
                R + I + "laws:\n  - {kind: tmtj, kp: [30, 30], kd: [60, 60], e_max: [1, 1]}\n",
                4, 46, "laws[0].e_max",
                "key 'e_max' applies only when laws[0].kind is mtj (it is tmtj)"},
        BadCase{"SectionForOtherRobot", "robot: {kind: planar_arm, mobile: {m_base: 5}}\n" + I + L,
                1, 27, "robot.mobile",
                "key 'mobile' applies only when robot.kind is mobile_arm (it is planar_arm)"},
        BadCase{"RisingKeyOnConstantPhase",
                R + I + L + "trajectory:\n  phase: {kind: constant, tau: 2}\n", 5, 27,
                "trajectory.phase.tau", "applies only when trajectory.phase.kind is rising"},
        BadCase{"TrajectoryForOtherRobot", R + I + L + "trajectory: {kind: ellipse}\n", 4, 20,
                "trajectory.kind", "ellipse has 3 task axes (x, y, theta) but robot planar_arm "
                                   "has 2: use perturbed_circle"},
        BadCase{"NotAnInteger", R + I + L + "sim: {substeps: 1.5}\n", 4, 17, "sim.substeps",
                "value '1.5' is not an integer"},
        BadCase{"IntegerOutOfRange", R + I + L + "sim: {seed: -1}\n", 4, 13, "sim.seed",
                "value -1 out of range: must be >= 0"},
        BadCase{"IntegerTooLarge", R + I + L + "sim: {seed: 18446744073709551616}\n", 4, 13,
                "sim.seed", "too large: must be < 2^64"},
        BadCase{"NotABool",
                R + I + "laws:\n  - {kind: tmtj, kp: [30, 30], kd: [60, 60], filter: yes}\n", 4,
                54, "laws[0].filter", "expected true or false, got 'yes'"},
        BadCase{"CutoffAboveNyquist",
                R + I + "laws:\n  - {kind: tmtj, kp: [30, 30], kd: [60, 60], cutoff_hz: 60}\n", 4,
                57, "laws[0].cutoff_hz", "value 60 out of range: must be < 1 / (2 sim.dt) = 50"},
        BadCase{"CentreOfMassOffTheLink", "robot:\n  kind: planar_arm\n  planar: {l1: 0.4}\n" + I + L,
                3, 11, "robot.planar.lc1",
                "the default 0.5 out of range: must be <= robot.planar.l1 = 0.4"},
        BadCase{"DurationBelowDt", R + I + L + "sim: {dt: 0.1, duration: 0.05}\n", 4, 26,
                "sim.duration", "must be >= sim.dt = 0.1"},
        BadCase{"TooManySamples", R + I + L + "sim: {dt: 1e-6, duration: 100}\n", 4, 27,
                "sim.duration", "at most 1000000"},
        BadCase{"AstronomicalSamples", R + I + L + "sim: {dt: 1e-300, duration: 1e300}\n", 4,
                29, "sim.duration", "samples: at most 1000000"},
        BadCase{"TAfterBeyondDuration", R + I + L + "sim: {duration: 2}\n", 4, 6, "sim.t_after",
                "the default 5 out of range: must be <= sim.duration = 2"},
        BadCase{"NullValue", R + I + L + "sim:\n  dt:\n", 5, 3, "sim.dt",
                "expected a number, got nothing (null)"},
        BadCase{"DuplicateKey", R + I + L + "sim: {dt: 0.01, dt: 0.02}\n", 4, 17, "sim.dt",
                "duplicate key 'dt' (also at line 4)"},
        BadCase{"DuplicateTopKey", R + I + L + "robot: {kind: mobile_arm}\n", 4, 1, "robot",
                "duplicate key 'robot' (also at line 1)"},
        BadCase{"BadPiExpression", R + "initial: {q: [0.03, 2pi]}\n" + L, 2, 21, "initial.q",
                "value '2pi' is not a number or a pi expression"},
        BadCase{"PiDividedByZero", R + "initial: {q: [0.03, pi/0]}\n" + L, 2, 21, "initial.q",
                "value 'pi/0' divides by zero"},
        BadCase{"HugeNumber", R + "initial: {q: [1e999, 0]}\n" + L, 2, 15, "initial.q",
                "value 1e999 is too large for a double"},
        BadCase{"InvalidLabel",
                R + I + "laws:\n  - {kind: tj, label: my law, kp: [30, 30], kd: [60, 60]}\n", 4,
                23, "laws[0].label", "value 'my law' is not a valid label"},
        BadCase{"TitleOnOneLine", "title: |\n  two\n  lines\n" + R + I + L, 1, 8, "title",
                "a title is one line"},
        BadCase{"DeepNesting", std::string(600, '[') + "\n", 2, 1, "",
                "YAML nested too deeply"},
        BadCase{"InvalidUtf8InKey", R + I + L + "s\xff\xc3\xa9m: 1\n", 4, 1, "s?\xc3\xa9m",
                "unknown key 's?\xc3\xa9m'"},
        BadCase{"Latin1Title", "title: caf\xe9\n" + R + I + L, 1, 8, "title",
                "value 'caf?' is not valid UTF-8 (byte 0xe9 at offset 3): save the file as UTF-8"},
        BadCase{"InvalidId", "id: ../etc\n" + R + I + L, 1, 5, "id", "is not a valid id"},
        BadCase{"SyntaxError", R + I + L + "sim: {dt: 0.01\n", 5, 1, "",
                "YAML syntax error: end of map flow not found"},
        BadCase{"TabIndent", R + I + L + "sim:\n\tdt: 0.01\n", 5, 4, "", "YAML syntax error"},
        BadCase{"EmptyDocument", "", 0, 0, "", "empty document"},
        BadCase{"OnlyComments", "# nothing here\n", 0, 0, "", "empty document"},
        BadCase{"DocumentIsAList", "- 1\n- 2\n", 1, 1, "",
                "the document is a list: expected a map of keys"},
        BadCase{"DocumentIsAScalar", "hello\n", 1, 1, "", "the document is 'hello'"},
        BadCase{"TwoDocuments", kMinimal + "---\n" + kMinimal, 4, 1, "",
                "the file holds more than one YAML document: a scenario is one"},
        BadCase{"StrayComma", ",\n", 1, 1, "", "YAML syntax error: unexpected ','"},
        BadCase{"StrayCommaAfterMap", kMinimal + ", x\n", 4, 1, "", "YAML syntax error"},
        BadCase{"NonScalarKey", R + I + L + "? [a, b]\n: 1\n", 4, 3, "",
                "a key must be a name, got a list"},
        BadCase{"TooManyLaws",
                R + I + "laws: [" + [] {
                  std::string s;
                  for (int i = 0; i < 33; ++i)
                    s += std::string(i ? ", " : "") + "{kind: tj, label: l" + std::to_string(i) +
                         ", kp: [1, 1], kd: [1, 1]}";
                  return s;
                }() + "]\n",
                3, 7, "laws", "the list holds 33 laws: at most 32"},
        BadCase{"MergeKeyNotAMap", R + I + L + "sim: {<<: 3}\n", 4, 11, "sim.<<",
                "a merge key takes a map or a list of maps"},
        BadCase{"MergeCycle", R + I + L + "sim: &s {dt: 0.01, <<: *s}\n", 4, 6, "sim.<<",
                "merge keys nested deeper than 8"}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(Loader, LargeInputsFailFast) {
  // Large inputs (a quarter of the size limit each): the loader must answer in linear time.
  std::string many_keys;
  for (int i = 0; many_keys.size() < 250000; ++i) many_keys.append("k").append(std::to_string(i)).append(": 1\n");
  EXPECT_THROW((void)parse_scenario(many_keys, "big.yaml"), ScenarioError);
  std::string duplicates = "sim:\n";
  while (duplicates.size() < 250000) duplicates += "  dt: 1\n";
  EXPECT_THROW((void)parse_scenario(R + I + L + duplicates, "big.yaml"), ScenarioError);
  std::string long_list = R + "initial: {q: [";
  while (long_list.size() < 250000) long_list += "1, ";
  long_list += "1]}\n" + L;
  EXPECT_THROW((void)parse_scenario(long_list, "big.yaml"), ScenarioError);
  try {
    (void)parse_scenario(std::string(kMaxScenarioFileBytes + 1, ' '), "huge.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(e.message().find("at most"), std::string::npos) << e.what();
  }
}

TEST(Loader, MissingFileIsReportedWithLineZero) {
  const fs::path p = kSource / "scenarios" / "no_such_scenario.yaml";
  try {
    (void)load_scenario(p);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.column(), 0);
    EXPECT_EQ(e.file(), p.string());
    EXPECT_NE(e.message().find("no such file"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()), p.string() + ": " + e.message());
  }
}

TEST(Loader, DirectoryIsReported) {
  EXPECT_THROW((void)load_scenario(kSource / "scenarios"), ScenarioError);
}

// ---------------------------------------------------------------------------------------------
// Values

TEST(Loader, PiExpressions) {
  const Scenario sc = parse_scenario(
      "robot: {kind: mobile_arm}\n"
      "initial: {q: [pi, -pi/4, 5*pi/6], qdot: [\"pi/2\", 2*pi, pi - 0.03]}\n"
      "trajectory: {ellipse: {theta0: 0.5 * pi / 3 + 1}, phase: {w: \"- pi\"}}\n"
      "laws: [{kind: tj, kp: [30, 30, 30], kd: [60, 60, 60]}]\n",
      "pi.yaml");
  EXPECT_DOUBLE_EQ(sc.q0(0), kPi);
  EXPECT_DOUBLE_EQ(sc.q0(1), -kPi / 4);
  EXPECT_DOUBLE_EQ(sc.q0(2), 5 * kPi / 6);
  EXPECT_DOUBLE_EQ(sc.qdot0(0), kPi / 2);
  EXPECT_DOUBLE_EQ(sc.qdot0(1), 2 * kPi);
  EXPECT_DOUBLE_EQ(sc.qdot0(2), kPi - 0.03);
  EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.theta0, 0.5 * kPi / 3 + 1);
  EXPECT_DOUBLE_EQ(sc.trajectory.phase.w, -kPi);
}

TEST(Loader, PlainNumberForms) {
  const Scenario sc = parse_scenario(
      "robot: {kind: planar_arm, gravity: [+1.5e1, -.5]}\n"
      "initial: {q: [1., 0]}\n"
      "sim: {dt: 1E-2, seed: 18446744073709551615}\n"
      "laws: [{kind: tj, kp: [30, 30], kd: [60, 60]}]\n",
      "n.yaml");
  EXPECT_EQ(sc.robot.planar.gravity, Eigen::Vector2d(15.0, -0.5));
  EXPECT_DOUBLE_EQ(sc.q0(0), 1.0);
  EXPECT_DOUBLE_EQ(sc.sim.dt, 0.01);
  EXPECT_EQ(sc.sim.seed, 18446744073709551615ull);
}

TEST(Loader, DefaultsApply) {
  const Scenario sc = parse_scenario(kMinimal, "dir/my scenario.yaml");
  EXPECT_EQ(sc.id, "my_scenario");  // the file stem, made a valid id
  EXPECT_EQ(sc.title, sc.id);
  EXPECT_EQ(sc.description, "");
  EXPECT_EQ(sc.source, fs::path("dir/my scenario.yaml"));
  EXPECT_EQ(sc.robot.kind, RobotSpec::Kind::planar_arm);
  const PlanarArmParams arm;  // the library's defaults are the chapter's
  EXPECT_EQ(sc.robot.planar.m1, arm.m1);
  EXPECT_EQ(sc.robot.planar.I1, arm.I1);
  EXPECT_EQ(sc.robot.planar.m2, arm.m2);
  EXPECT_EQ(sc.robot.planar.I2, arm.I2);
  EXPECT_EQ(sc.robot.planar.l1, arm.l1);
  EXPECT_EQ(sc.robot.planar.lc2, arm.lc2);
  EXPECT_TRUE(sc.robot.planar.gravity.isZero());
  EXPECT_EQ(sc.qdot0, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(sc.trajectory.kind, TrajectorySpec::Kind::perturbed_circle);
  const PerturbedCircleParams circle;
  EXPECT_DOUBLE_EQ(sc.trajectory.circle.radius, circle.radius);
  EXPECT_DOUBLE_EQ(sc.trajectory.circle.phase0, circle.phase0);
  EXPECT_DOUBLE_EQ(sc.trajectory.circle.ripple, circle.ripple);
  EXPECT_DOUBLE_EQ(sc.trajectory.circle.harmonic, circle.harmonic);
  EXPECT_EQ(sc.trajectory.phase.kind, PhaseParams::Kind::constant);
  EXPECT_DOUBLE_EQ(sc.trajectory.phase.w, 1.0);
  const SimConfig sim;
  EXPECT_EQ(sc.sim.dt, sim.dt);
  EXPECT_EQ(sc.sim.duration, sim.duration);
  EXPECT_EQ(sc.sim.substeps, sim.substeps);
  EXPECT_EQ(sc.sim.t_after, sim.t_after);
  EXPECT_EQ(sc.sim.seed, sim.seed);
  EXPECT_EQ(sc.sim.divergence_error, sim.divergence_error);
  EXPECT_EQ(sc.sim.disturbance.kind, ActuatorDisturbance::Kind::none);
  EXPECT_EQ(sc.sim.disturbance.amplitude, 0.2);
  EXPECT_EQ(sc.sim.disturbance.constant, 1.0);
  EXPECT_EQ(sc.sim.noise.qdot_relative, 0.0);
  EXPECT_EQ(sc.sim.saturation.limit.size(), 0);
  ASSERT_EQ(sc.laws.size(), 1u);
  EXPECT_EQ(sc.laws[0].label, "tj");
  EXPECT_EQ(sc.laws[0].kp, diag({30, 30}));
}

TEST(Loader, Utf8TextLoads) {
  const Scenario sc = parse_scenario("title: \"Caf\xc3\xa9, \xce\xb8 = \xcf\x80/2\"\n"
                                     "description: |\n  two\n  lines\n" + kMinimal,
                                     "u.yaml");
  EXPECT_EQ(sc.title, "Caf\xc3\xa9, \xce\xb8 = \xcf\x80/2");
  EXPECT_EQ(sc.description, "two\nlines\n");
}

TEST(Loader, LawDefaults) {
  const Scenario sc = parse_scenario(
      "robot: {kind: mobile_arm}\n"
      "initial: {q: [1, 0, 3]}\n"
      "laws:\n"
      "  - {kind: tmtj, kp: [30, 30, 30], kd: [60, 60, 60]}\n"
      "  - {kind: mb, kp: [30, 30, 30], kd: [60, 60, 60]}\n",
      "d.yaml");
  EXPECT_EQ(sc.robot.kind, RobotSpec::Kind::mobile_arm);
  EXPECT_EQ(sc.robot.mobile.m_base, 5.0);
  EXPECT_EQ(sc.trajectory.kind, TrajectorySpec::Kind::ellipse);
  const EllipseParams ellipse;
  EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.theta0, ellipse.theta0);
  EXPECT_DOUBLE_EQ(sc.trajectory.ellipse.a_theta, ellipse.a_theta);
  EXPECT_EQ(sc.laws[0].r, 1.5);
  EXPECT_EQ(sc.laws[0].s, 1.5);
  EXPECT_TRUE(sc.laws[0].filter);
  EXPECT_EQ(sc.laws[0].cutoff_hz, 5.0);
  EXPECT_EQ(sc.laws[1].form, MbLaw<>::Form::task_space);
  EXPECT_EQ(sc.laws[1].min_rcond, 1e-10);
}

TEST(Loader, FullGainMatrixAndRisingPhaseAndSaturation) {
  const Scenario sc = parse_scenario(
      "robot: {kind: planar_arm}\n"
      "initial: {q: [0.03, 1.5]}\n"
      "trajectory: {phase: {kind: rising, w: 1, w_final: 3, tau: 1, reading: product}}\n"
      "sim: {torque_limit: [100, 50], substeps: 4}\n"
      "laws:\n"
      "  - kind: tmtj\n"
      "    label: tmtj-full\n"
      "    kp: [[30, 5], [5, 30]]\n"
      "    kd: [60, 60]\n"
      "    filter: false\n",
      "g.yaml");
  Eigen::MatrixXd kp(2, 2);
  kp << 30, 5, 5, 30;
  EXPECT_EQ(sc.laws[0].kp, kp);
  EXPECT_EQ(sc.laws[0].label, "tmtj-full");
  EXPECT_FALSE(sc.laws[0].filter);
  EXPECT_EQ(sc.trajectory.phase.kind, PhaseParams::Kind::rising);
  EXPECT_EQ(sc.trajectory.phase.reading, PhaseParams::Reading::product);
  EXPECT_EQ(sc.sim.saturation.limit, vec({100, 50}));
  EXPECT_EQ(sc.sim.substeps, 4);
}

TEST(Loader, MergeKeysOverride) {
  const Scenario sc = parse_scenario(
      "robot: {kind: planar_arm}\n"
      "initial: {q: [0.03, 1.5]}\n"
      "laws:\n"
      "  - &mtj {kind: mtj, kp: [30, 30], kd: [60, 60], e_max: [1, 1], edot_max: [10, 10]}\n"
      "  - {<<: *mtj, label: mtj_soft, e_max: [2, 2]}\n",
      "m.yaml");
  ASSERT_EQ(sc.laws.size(), 2u);
  EXPECT_EQ(sc.laws[1].kind, LawKind::mtj);
  EXPECT_EQ(sc.laws[1].label, "mtj_soft");
  EXPECT_EQ(sc.laws[1].e_max, vec({2, 2}));
  EXPECT_EQ(sc.laws[1].edot_max, vec({10, 10}));
}

TEST(Loader, ParsedScenarioAlwaysBuilds) {
  // The library's own validators agree with the loader on a scenario near the limits.
  const Scenario sc = parse_scenario(
      "robot: {kind: planar_arm, planar: {I1: 0, I2: 0, lc1: 1, lc2: 0}}\n"
      "initial: {q: [0, 0]}\n"
      "sim: {dt: 0.5, duration: 0.5, t_after: 0.5, disturbance: {kind: constant, constant: -1}}\n"
      "laws: [{kind: tmtj, kp: [1e-300, 1e300], kd: [1, 1], cutoff_hz: 0.999, r: 1e-300}]\n",
      "edge.yaml");
  const auto model = make_model(sc.robot);
  EXPECT_NO_THROW((void)make_trajectory(sc.trajectory));
  EXPECT_NO_THROW(sc.sim.validate(model->dof()));
  EXPECT_NO_THROW((void)make_controller(sc.laws[0], model->dof(), sc.sim.dt));
}

// ---------------------------------------------------------------------------------------------
// Fuzzing regressions: each input either loads or is a ScenarioError, nothing else.

TEST(FuzzRegressions, NeverCrash) {
  const fs::path dir = kSource / "tests" / "data" / "fuzz_regressions";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    SCOPED_TRACE(e.path().filename().string());
    try {
      (void)load_scenario(e.path());
    } catch (const ScenarioError&) {
      // expected for most of them
    }
  }
  EXPECT_GT(files, 0);
}

// ---------------------------------------------------------------------------------------------
// The schema table and its documentation

TEST(Schema, DocOnDiskMatchesGenerator) {
  const fs::path doc = kSource / "docs" / "scenario-schema.md";
  const std::string on_disk = read_file(doc);
  EXPECT_TRUE(on_disk == scenario_schema_markdown())
      << doc << " is out of date with the schema table in src/io/scenario_schema.cpp.\n"
      << "Regenerate it: scripts/gen-schema-doc.sh   (runs `tmtj schema > docs/scenario-schema.md`)";
}

TEST(Schema, ExampleLoads) {
  const Scenario sc = parse_scenario(scenario_schema_example(), "example.yaml");
  EXPECT_EQ(sc.id, "example_fixed_base");
  EXPECT_EQ(sc.laws.size(), 2u);
}

TEST(Schema, TableIsConsistent) {
  for (const SchemaEntry& e : scenario_schema()) {
    SCOPED_TRACE(e.key);
    // Every key's section is in the table, before it.
    const auto dot = e.key.rfind('.');
    if (dot != std::string::npos) {
      std::string parent = e.key.substr(0, dot);
      if (parent.ends_with("[]")) parent.resize(parent.size() - 2);
      const SchemaEntry* p = find_schema_entry(parent);
      ASSERT_NE(p, nullptr);
      EXPECT_LT(p, &e);
    }
    if (e.type == SchemaType::enumeration) {
      EXPECT_FALSE(e.choices.empty());
      if (!e.default_value.empty() && !e.computed_default) {
        EXPECT_NE(std::find(e.choices.begin(), e.choices.end(), e.default_value), e.choices.end());
      }
    }
    if (e.type == SchemaType::vector || e.type == SchemaType::gain) {
      EXPECT_NE(e.length, LengthRule::none);
    }
    EXPECT_FALSE(e.required && !e.default_value.empty() && !e.computed_default);
    EXPECT_FALSE(e.description.empty());
    if (!e.when_key.empty()) {
      const SchemaEntry* w = find_schema_entry(e.when_key);
      ASSERT_NE(w, nullptr);
      EXPECT_EQ(w->type, SchemaType::enumeration);
      for (const std::string& v : e.when_values)
        EXPECT_NE(std::find(w->choices.begin(), w->choices.end(), v), w->choices.end()) << v;
    }
  }
}

TEST(Schema, MarkdownDocumentsEveryKey) {
  const std::string md = scenario_schema_markdown();
  for (const SchemaEntry& e : scenario_schema())
    EXPECT_NE(md.find("| `" + e.key + "` |"), std::string::npos) << e.key;
}
