// The execution journal's storage: what is written reads back to the bit (resume compares
// re-derived values with recorded ones exactly), the run header and the per-primitive rows make
// the resume point, and a journal that cannot be continued is refused with its file and why.
#include "maintbot/journal/journal.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "maintbot/journal/codec.hpp"
#include "maintbot/journal/sqlite.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::journal {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh folder per test.
class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("maintbot_journal_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const fs::path kScenario = fs::path(MAINTBOT_SOURCE_DIR) / "scenarios/peg_in_hole/assembly.yaml";
const fs::path kArm = fs::path(MAINTBOT_SOURCE_DIR) / "robots/lwa4p/lwa4p.xml";

// Values whose decimal forms are long: a lossy codec would change their last bits.
Pose awkward_pose(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Vector3(n(rng), n(rng) / 3.0, std::sqrt(2.0) * 1e-7);
  return X;
}

skills::ApResult awkward_result(std::mt19937_64& rng) {
  skills::ApResult r;
  r.outcome = skills::ApOutcome::kTimeout;
  r.signal = skills::ApResult::Signal::kCamOut;
  r.detail = "bit slipped \"off\" the head\n(0.7 N·m)";
  r.times = {1.0 / 3.0, 2.0 / 7.0, 1e-300, 0.1 + 0.2};
  r.X_WT = awkward_pose(rng);
  r.mounted_tool = 1;
  r.X_WC_observed = awkward_pose(rng);
  r.process_done = true;
  return r;
}

bool bit_equal(const Pose& a, const Pose& b) { return a.matrix() == b.matrix(); }

TEST(JournalCodec, ResultsPosesOptionsAndExecutorStateRoundTripToTheBit) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const Pose X = awkward_pose(rng);
    EXPECT_TRUE(bit_equal(pose_from_json(nlohmann::json::parse(pose_to_json(X).dump())), X));
  }
  const skills::ApResult r = awkward_result(rng);
  const skills::ApResult back = result_from_json(nlohmann::json::parse(result_to_json(r).dump()));
  EXPECT_EQ(back.outcome, r.outcome);
  EXPECT_EQ(back.signal, r.signal);
  EXPECT_EQ(back.detail, r.detail);
  EXPECT_EQ(back.times.path, r.times.path);
  EXPECT_EQ(back.times.vsc, r.times.vsc);
  EXPECT_EQ(back.times.ftc, r.times.ftc);
  EXPECT_EQ(back.times.idle, r.times.idle);
  EXPECT_TRUE(bit_equal(back.X_WT, r.X_WT));
  EXPECT_EQ(back.mounted_tool, r.mounted_tool);
  EXPECT_EQ(back.held_object, std::nullopt);
  ASSERT_TRUE(back.X_WC_observed);
  EXPECT_TRUE(bit_equal(*back.X_WC_observed, *r.X_WC_observed));
  EXPECT_TRUE(back.process_done);

  experiments::TrialOptions o;
  o.profile = "paper";
  o.seed = 18446744073709551557ull;  // the largest 64-bit prime: no double in between
  o.index = 7;
  o.ft_noise = 1.0 / 3.0;
  o.randomize = false;
  o.perception = experiments::PerceptionMode::kNoiseModel;
  o.transfers = execution::TransferMethod::kGlobalSearch;
  o.variant = "missing_screw";
  o.obstacles.push_back({awkward_pose(rng), Vector3(0.1, 1.0 / 3.0, 0.7)});
  o.execute = false;
  const experiments::TrialOptions ob =
      options_from_json(nlohmann::json::parse(options_to_json(o).dump()));
  EXPECT_EQ(options_to_json(ob), options_to_json(o));
  EXPECT_EQ(ob.seed, o.seed);
  EXPECT_EQ(ob.transfers, o.transfers);
  ASSERT_EQ(ob.obstacles.size(), 1u);
  EXPECT_TRUE(bit_equal(ob.obstacles[0].X_WB, o.obstacles[0].X_WB));

  execution::RobotExecutor::CarriedState s{2.0 * M_PI / 12.0, 1.0 / 7.0, true,
                                           Wrench::Constant(0.1 + 0.2), 10};
  const auto sb = executor_from_json(nlohmann::json::parse(executor_to_json(s).dump()));
  EXPECT_EQ(sb.phi, s.phi);
  EXPECT_EQ(sb.turned, s.turned);
  EXPECT_EQ(sb.in_contact, s.in_contact);
  EXPECT_TRUE(sb.ft_bias == s.ft_bias);
  EXPECT_EQ(sb.ft_bias_samples, s.ft_bias_samples);
}

// Writes the header and `ended` primitives (and starts one more when `interrupted`), as a trial
// does; returns the snapshot bytes of the last ended one.
struct Written {
  std::string last_snapshot;
  experiments::TrialWorld world;
  skills::WorldState world_state;
};

Written write_run(const fs::path& path, const model::Assembly& prior, int ended, bool interrupted,
                  const fs::path& scenario = kScenario) {
  std::mt19937_64 rng(5);
  std::unique_ptr<Journal> journal = Journal::create(path, {scenario, 3, 1}, prior);
  experiments::TrialOptions options;
  options.seed = 3;
  options.arm_mjcf = kArm.string();
  Written w;
  w.world.X_WA_true = awkward_pose(rng);
  w.world.X_WA_perceived = awkward_pose(rng);
  perception::Observation o;
  o.component = 1;
  o.name = prior.component(1).name;
  o.status = perception::ComponentStatus::kDisplaced;
  o.X_WC = awkward_pose(rng);
  o.X_WC_prior = awkward_pose(rng);
  o.rms_m = 1.0 / 3.0;
  w.world.observations.push_back(o);
  w.world.perception.method = "rendered";
  w.world.perception.frames = 7;
  w.world.perception.coverage = 0.1 + 0.2;
  const planning::Plan plan{planning::PlanSense::kDisassembly, {planning::PlanStep{}}};
  journal->begin({options, w.world, plan, 0.25});
  w.world_state = skills::WorldState::nominal(prior, awkward_pose(rng));
  for (int k = 0; k < ended + (interrupted ? 1 : 0); ++k) {
    skills::SkillPrimitive ap;
    ap.kind = k == 0 ? skills::ApKind::kGetTool : skills::ApKind::kProcess;
    ap.name = k == 0 ? "getTool" : "turn";
    ap.component = k == 0 ? std::nullopt : std::optional<std::size_t>(1);
    ap.mp_index = static_cast<std::size_t>(k / 2);
    ap.hm.X_WG = awkward_pose(rng);
    const auto stage =
        k < 2 ? experiments::TrialStage::kDisassembly : experiments::TrialStage::kAssembly;
    journal->primitive_started(stage, {ap, planning::PlanSense::kDisassembly,
                                       skills::ApPhase::kProcess, 0, 1.5 * k, std::size_t(0)});
    if (k == ended) break;
    skills::ApRecord record;
    record.ap = ap;
    record.result = awkward_result(rng);
    record.t_end = 1.5 * k + 1.0;
    w.world_state.robot.X_WT = record.result.X_WT;
    // Snapshot bytes with NULs and high bytes: the blob must not be treated as text.
    std::string snapshot(1000 + static_cast<std::size_t>(k), '\0');
    for (char& c : snapshot) c = static_cast<char>(rng() & 0xff);
    w.last_snapshot = snapshot;
    journal->primitive_ended(stage, record, w.world_state,
                             {snapshot,
                              {0.5, 0.25, k % 2 == 0, Wrench::Constant(k), k},
                              2.0 * k,
                              std::vector<execution::PathQuery>(
                                  static_cast<std::size_t>(k),
                                  {"rrt_connect", true, "", 1.0 / 3.0, 40, 2.5})});
  }
  return w;
}

TEST_F(JournalTest, WrittenRunReadsBackAsItsResumePoint) {
  const model::Assembly prior = model::load_assembly(kScenario);
  const fs::path path = dir_ / "run.sqlite";
  const Written w = write_run(path, prior, 3, true);

  const JournalProgress progress = read_progress(path);
  EXPECT_TRUE(progress.started);
  EXPECT_FALSE(progress.finished);
  EXPECT_EQ(progress.primitives_started, 4);
  EXPECT_EQ(progress.primitives_ended, 3);
  EXPECT_EQ(progress.world, world_to_json(w.world_state, prior).dump());

  const ResumePoint point = Journal::read(path);
  EXPECT_EQ(point.context.scenario, kScenario);
  EXPECT_EQ(point.context.campaign_seed, 3u);
  EXPECT_EQ(point.options.seed, 3u);
  EXPECT_EQ(point.options.arm_mjcf, kArm.string());
  EXPECT_TRUE(bit_equal(point.resume.world.X_WA_true, w.world.X_WA_true));
  EXPECT_TRUE(bit_equal(point.resume.world.X_WA_perceived, w.world.X_WA_perceived));
  EXPECT_EQ(point.resume.planning_time_ms, 0.25);
  ASSERT_EQ(point.resume.world.observations.size(), 1u);
  const perception::Observation& ob = point.resume.world.observations[0];
  EXPECT_EQ(ob.component, 1u);
  EXPECT_EQ(ob.name, prior.component(1).name);
  EXPECT_EQ(ob.status, perception::ComponentStatus::kDisplaced);
  EXPECT_TRUE(bit_equal(ob.X_WC, w.world.observations[0].X_WC));
  EXPECT_TRUE(bit_equal(ob.X_WC_prior, w.world.observations[0].X_WC_prior));
  EXPECT_EQ(ob.rms_m, 1.0 / 3.0);
  EXPECT_EQ(point.resume.world.perception.method, "rendered");
  EXPECT_EQ(point.resume.world.perception.frames, 7);
  EXPECT_EQ(point.resume.world.perception.coverage, 0.1 + 0.2);
  ASSERT_EQ(point.resume.checkpoint.paths.size(), 2u);  // those of the last ended primitive
  EXPECT_EQ(point.resume.checkpoint.paths[1].planning_time_ms, 1.0 / 3.0);
  EXPECT_EQ(point.resume.checkpoint.paths[1].collision_checks, 40u);
  ASSERT_EQ(point.resume.done.size(), 3u);
  EXPECT_EQ(point.resume.done[0].name, "getTool");
  EXPECT_EQ(point.resume.done[0].kind, skills::ApKind::kGetTool);
  EXPECT_EQ(point.resume.done[0].component, std::nullopt);
  EXPECT_EQ(point.resume.done[2].component, 1u);
  EXPECT_EQ(point.resume.done[2].mp_index, 1u);
  EXPECT_EQ(point.resume.done[2].stage, experiments::TrialStage::kAssembly);
  EXPECT_EQ(point.resume.done[1].result.detail, "bit slipped \"off\" the head\n(0.7 N·m)");
  EXPECT_EQ(point.resume.checkpoint.sim, w.last_snapshot);
  EXPECT_EQ(point.resume.checkpoint.sim_time_s, 4.0);
  EXPECT_EQ(point.resume.checkpoint.executor.ft_bias_samples, 2);
  EXPECT_TRUE(point.resume.checkpoint.executor.in_contact);
  EXPECT_THAT(point.interrupted, HasSubstr("primitive 3 'turn'"));
}

TEST_F(JournalTest, ResumeRefusesAnotherPlanAndAnotherWorld) {
  const model::Assembly prior = model::load_assembly(kScenario);
  const fs::path path = dir_ / "run.sqlite";
  const Written w = write_run(path, prior, 2, false);
  const ResumePoint point = Journal::read(path);
  const std::unique_ptr<Journal> journal = Journal::resume(path, point, prior);
  const planning::Plan other{planning::PlanSense::kDisassembly, {}};
  EXPECT_THROW(journal->begin({point.options, point.resume.world, other, 0.25}),
               experiments::ResumeError);
  skills::WorldState moved = w.world_state;
  moved.robot.X_WT.translation().x() += 1e-12;
  EXPECT_THROW(journal->resumed(moved), experiments::ResumeError);
  journal->resumed(w.world_state);  // the recorded one is accepted
}

TEST_F(JournalTest, OneProcessAtATimeContinuesARun) {
  const model::Assembly prior = model::load_assembly(kScenario);
  const fs::path path = dir_ / "run.sqlite";
  (void)write_run(path, prior, 2, false);
  const ResumePoint point = Journal::read(path);
  {
    const std::unique_ptr<Journal> first = Journal::resume(path, point, prior);
    // A second writer (here in the same process; the lock is per open file description) is
    // refused while the first lives; reading stays possible.
    try {
      (void)Journal::resume(path, point, prior);
      ADD_FAILURE() << "two writers on one journal";
    } catch (const JournalError& e) {
      EXPECT_THAT(e.what(), HasSubstr("in use by another maintbot process"));
    }
    EXPECT_EQ(read_progress(path).primitives_ended, 2);
  }
  EXPECT_NO_THROW((void)Journal::resume(path, point, prior));  // released with the first
}

// The message of the JournalError `read` throws for `path`.
std::string refusal(const fs::path& path) {
  try {
    (void)Journal::read(path);
  } catch (const JournalError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST_F(JournalTest, BadJournalsAreRefusedNamingTheFileAndWhy) {
  const model::Assembly prior = model::load_assembly(kScenario);
  const fs::path missing = dir_ / "missing.sqlite";
  EXPECT_EQ(refusal(missing), "journal '" + missing.string() + "': no such file");

  const fs::path text = dir_ / "text.sqlite";
  std::ofstream(text) << "this is not a database, it only has the suffix of one\n";
  EXPECT_THAT(refusal(text), HasSubstr("not a maintbot journal (not an SQLite database)"));

  const fs::path foreign = dir_ / "foreign.sqlite";
  internal::Database(foreign, internal::Database::Mode::kCreate).exec("CREATE TABLE t (x);");
  EXPECT_THAT(refusal(foreign), HasSubstr("not a maintbot journal"));

  const fs::path future = dir_ / "future.sqlite";
  (void)write_run(future, prior, 1, false);
  internal::Database(future, internal::Database::Mode::kReadWrite)
      .exec("UPDATE meta SET value = '3' WHERE key = 'schema_version';");
  EXPECT_THAT(refusal(future), HasSubstr("schema version 3, this maintbot reads version 2"));

  const fs::path headless = dir_ / "headless.sqlite";
  (void)Journal::create(headless, {kScenario, 1, 1}, prior);
  EXPECT_THAT(refusal(headless), HasSubstr("no run header"));

  const fs::path finished = dir_ / "finished.sqlite";
  {
    (void)write_run(finished, prior, 1, false);
    const ResumePoint point = Journal::read(finished);
    const std::unique_ptr<Journal> journal = Journal::resume(finished, point, prior);
    experiments::TrialRecord record;
    record.success = true;
    journal->finished(record);
  }
  EXPECT_THAT(refusal(finished), HasSubstr("the run already finished"));
  EXPECT_THAT(refusal(finished), HasSubstr("(succeeded); nothing to resume"));
  EXPECT_TRUE(read_progress(finished).finished);

  // The scenario file changed after the run started: the rebuilt trial would be another one.
  const fs::path scenario = dir_ / "assembly.yaml";
  fs::copy_file(kScenario, scenario);
  const fs::path changed = dir_ / "changed.sqlite";
  (void)write_run(changed, prior, 1, false, scenario);
  std::ofstream(scenario, std::ios::app) << "# edited\n";
  EXPECT_THAT(refusal(changed), HasSubstr("is not what it was when the run started"));

  // A journal is never overwritten.
  try {
    (void)Journal::create(finished, {kScenario, 1, 1}, prior);
    ADD_FAILURE() << "an existing journal was overwritten";
  } catch (const JournalError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exists already"));
  }
}

}  // namespace
}  // namespace maintbot::journal
