// The learned inertial odometry's data from the harness, and training on it:
//  - RunImuSequences hands the estimator's attitude and biases (never the
//    truth) to the network's input, at 200 Hz only;
//  - dataset files are validated with file, line and rule; the generator
//    hash is stable and moves when a scenario changes; scenarios generated
//    in parallel write the same files as in series;
//  - a tiny model trained for 200 steps on fixed-seed data from the harness
//    cuts its validation loss by at least half, and training is
//    deterministic.
// The data come from dead reckoning with a tactical IMU (no LiDAR), which
// keeps the test fast; the shipped dataset uses the LiDAR-inertial odometry.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/estimator/learned_imu/training.h"
#include "gauntlet/harness/dataset.h"
#include "gauntlet/harness/imu_training.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
namespace li = estimator::learned_imu;

// The office's short-loop rectangle at 1.5 m/s with 1.5 s stops at its
// corners: speed changes and turns every few seconds.
std::string ScenarioText(const std::string& name, int seeds, double duration_s, double rate_hz = 200.0) {
  return "gauntlet: 1\nname: " + name + "\nseed: 1\nseeds: " + std::to_string(seeds) +
         "\nduration_s: " + std::to_string(duration_s) +
         "\nworld: office\nplatform: ugv\n"
         "route: {type: waypoints, closed: true, points: [[-20, 0, 0, 1.5, 1.5], [-5, 0, 0, 1.5, 1.5], "
         "[-5, 8, 0, 1.5, 1.5], [-20, 8, 0, 1.5, 1.5]]}\n"
         "sensors:\n  imu: {preset: adis16448, rate_hz: " +
         std::to_string(rate_hz) + "}\nestimators:\n  - {name: dr, type: imu_dead_reckoning}\n";
}

const Catalog& TheCatalog() {
  static const Catalog catalog = BuildCatalog();
  return catalog;
}

// Fixed-seed data, generated once for the whole test binary.
const std::vector<li::ImuSequence>& Data() {
  static const std::vector<li::ImuSequence> data = [] {
    RunOptions options;
    options.threads = 2;
    return RunImuSequences(ParseScenario(ScenarioText("tiny", 3, 40.0), "tiny.yaml", TheCatalog()), options);
  }();
  return data;
}

TEST(RunImuSequences, CarriesTheEstimatorsAttitudeAndTheTruthApart) {
  const auto& data = Data();
  ASSERT_EQ(data.size(), 3u);
  const li::ImuSequence& s = data.front();
  EXPECT_EQ(s.name, "tiny/1");
  EXPECT_EQ(s.platform, "ugv");
  EXPECT_EQ(s.samples.size(), 8000u);  // 40 s at 200 Hz
  // Dead reckoning drifts: its attitude is not the truth's, and grows apart.
  const auto angle = [](const li::SequenceSample& x) { return x.q_WB_est.angularDistance(x.q_WB); };
  EXPECT_GT(angle(s.samples.back()), 0.0);
  EXPECT_GT(angle(s.samples.back()), angle(s.samples[10]));
  // Seeds differ (IMU noise), the route does not.
  EXPECT_NE(data[0].samples[100].w_I, data[1].samples[100].w_I);
}

TEST(RunImuSequences, NeedsA200HzImu) {
  const Scenario scenario = ParseScenario(ScenarioText("slow", 1, 2.0, 100.0), "slow.yaml", TheCatalog());
  EXPECT_THROW(RunImuSequences(scenario, {}), InputError);
}

// Writes a dataset file and one scenario under a temporary folder of the
// running test's own (CTest runs the tests of this file in parallel).
fs::path WriteDataset(const std::string& dataset_text, const std::string& scenario_text) {
  const fs::path dir = fs::temp_directory_path() /
                       ("gauntlet_dataset_test_" +
                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  std::ofstream(dir / "s.yaml") << scenario_text;
  std::ofstream(dir / "dataset.yaml") << dataset_text;
  return dir / "dataset.yaml";
}

std::string ErrorOf(const fs::path& path) {
  try {
    LoadDatasetSpec(path, TheCatalog());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetSpec, RejectsUnknownKeysAndSplitsNamingFileAndLine) {
  const std::string scenario = ScenarioText("s", 1, 3.0);
  fs::path p = WriteDataset("gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: trian}\n", scenario);
  EXPECT_NE(ErrorOf(p).find(p.string() + ":4:"), std::string::npos) << ErrorOf(p);
  EXPECT_NE(ErrorOf(p).find("must be train, validation or test"), std::string::npos) << ErrorOf(p);
  p = WriteDataset("gauntlet_dataset: 1\nname: d\nsequence:\n  - {scenario: s.yaml, split: train}\n", scenario);
  EXPECT_NE(ErrorOf(p).find(p.string() + ":3:1: sequence"), std::string::npos) << ErrorOf(p);
  p = WriteDataset("gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: train}\n",
                   ScenarioText("s", 1, 3.0, 100.0));
  EXPECT_NE(ErrorOf(p).find("must be sampled at 200 Hz"), std::string::npos) << ErrorOf(p);
}

TEST(DatasetSpec, GeneratorHashIsStableAndMovesWithTheScenario) {
  const std::string text = "gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: train}\n";
  fs::path p = WriteDataset(text, ScenarioText("s", 1, 3.0));
  const std::string a = DatasetGeneratorHash(LoadDatasetSpec(p, TheCatalog()), TheCatalog());
  EXPECT_EQ(a.size(), 16u);
  EXPECT_EQ(DatasetGeneratorHash(LoadDatasetSpec(p, TheCatalog()), TheCatalog()), a);
  // Another IMU preset: different data, different hash.
  std::string other = ScenarioText("s", 1, 3.0);
  other.replace(other.find("adis16448"), 9, "mti630");
  p = WriteDataset(text, other);
  EXPECT_NE(DatasetGeneratorHash(LoadDatasetSpec(p, TheCatalog()), TheCatalog()), a);
}

TEST(DatasetSpec, GeneratesAndReadsBackEveryRecordedBit) {
  const fs::path p = WriteDataset(
      "gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: validation}\n", ScenarioText("s", 2, 3.0));
  const fs::path out = p.parent_path() / "out";
  const auto manifest = GenerateDataset(LoadDatasetSpec(p, TheCatalog()), TheCatalog(), out, {});
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  const LoadedDataset back = ReadDataset(out);
  EXPECT_EQ(back.generator_hash, manifest["generator_hash"].get<std::string>());
  ASSERT_EQ(back.validation.size(), 2u);
  EXPECT_TRUE(back.train.empty());
  const auto direct = RunImuSequences(ParseScenario(ScenarioText("s", 2, 3.0), "s.yaml", TheCatalog()), {});
  ASSERT_EQ(back.validation[1].samples.size(), direct[1].samples.size());
  for (std::size_t j = 0; j < direct[1].samples.size(); ++j) {
    ASSERT_EQ(back.validation[1].samples[j].a_I, direct[1].samples[j].a_I) << j;
    ASSERT_EQ(back.validation[1].samples[j].q_WB_est.coeffs(), direct[1].samples[j].q_WB_est.coeffs()) << j;
  }
  fs::remove_all(p.parent_path());
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string GenerateError(const DatasetSpec& spec, const fs::path& out) {
  try {
    GenerateDataset(spec, TheCatalog(), out, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DatasetSpec, RefusesAnOutputFolderThatIsNotADataset) {
  // A generation replaces --out whole, so it checks before it runs and
  // deletes nothing it did not make.
  const fs::path p = WriteDataset("gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: train}\n",
                                  ScenarioText("s", 1, 2.0));
  const fs::path dir = p.parent_path();
  const DatasetSpec spec = LoadDatasetSpec(p, TheCatalog());
  // A file.
  std::ofstream(dir / "precious.txt") << "keep";
  EXPECT_THAT(GenerateError(spec, dir / "precious.txt"), ::testing::HasSubstr("exists and is not a folder"));
  // A folder of other files, with or without a trailing '/'.
  fs::create_directories(dir / "user");
  std::ofstream(dir / "user" / "notes.txt") << "keep";
  for (const std::string& out : {(dir / "user").string(), (dir / "user").string() + "/"}) {
    EXPECT_THAT(GenerateError(spec, out), ::testing::HasSubstr("holds files and no dataset.json")) << out;
  }
  // The dataset's own folder, even once it holds a dataset.json.
  EXPECT_THAT(GenerateError(spec, dir), ::testing::HasSubstr("holds files and no dataset.json"));
  std::ofstream(dir / "dataset.json") << "{}";
  EXPECT_THAT(GenerateError(spec, dir), ::testing::HasSubstr("an input of the dataset"));
  // The working folder.
  EXPECT_THAT(GenerateError(spec, fs::current_path()), ::testing::HasSubstr("dataset --out"));
  EXPECT_THAT(GenerateError(spec, ""), ::testing::HasSubstr("must name a folder"));
  EXPECT_EQ(ReadFile(dir / "precious.txt"), "keep");
  EXPECT_EQ(ReadFile(dir / "user" / "notes.txt"), "keep");
  EXPECT_TRUE(fs::exists(p));
  EXPECT_TRUE(fs::exists(dir / "s.yaml"));
  // An empty folder and an earlier dataset are replaced.
  fs::create_directories(dir / "empty");
  EXPECT_EQ(GenerateError(spec, dir / "empty"), "");
  EXPECT_TRUE(fs::exists(dir / "empty" / "dataset.json"));
  EXPECT_EQ(GenerateError(spec, dir / "empty"), "");
  fs::remove_all(dir);
}

TEST(DatasetSpec, ScenariosInParallelWriteTheSameFilesAsInSeries) {
  const fs::path p = WriteDataset(
      "gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: train}\n"
      "  - {scenario: t.yaml, split: validation}\n  - {scenario: u.yaml, split: test}\n",
      ScenarioText("s", 1, 2.0));
  std::ofstream(p.parent_path() / "t.yaml") << ScenarioText("t", 2, 2.0);
  std::ofstream(p.parent_path() / "u.yaml") << ScenarioText("u", 1, 3.0);
  const DatasetSpec spec = LoadDatasetSpec(p, TheCatalog());
  const fs::path series = p.parent_path() / "series";
  const fs::path parallel = p.parent_path() / "parallel";
  RunOptions two;
  two.threads = 2;
  const auto a = GenerateDataset(spec, TheCatalog(), series, {});
  const auto b = GenerateDataset(spec, TheCatalog(), parallel, two);
  EXPECT_EQ(a.dump(), b.dump());
  ASSERT_EQ(a["sequences"].size(), 4u);  // s/1, t/1, t/2, u/1 in the file's order
  EXPECT_EQ(a["sequences"][3]["split"], "test");
  for (const auto& s : a["sequences"]) {
    const std::string rel = s["file"].get<std::string>();
    EXPECT_EQ(ReadFile(series / rel), ReadFile(parallel / rel)) << rel;
    EXPECT_FALSE(ReadFile(series / rel).empty()) << rel;
  }
  fs::remove_all(p.parent_path());
}

li::TrainOptions TinyOptions(int steps) {
  li::TrainOptions o;
  o.steps = steps;
  o.batch = 8;
  o.sequence_windows = 3;
  o.learning_rate = 3e-3;
  o.mse_steps = steps;  // MSE throughout: the figure is a velocity MSE
  o.validate_every = 50;
  // No yaw augmentation: a random heading hides the forward axis of a
  // wheeled robot, which a 200-step model cannot relearn; the figure is
  // about the optimisation, the augmentations have their own tests.
  o.yaw_range_deg = 0.0;
  o.seed = 7;
  return o;
}

li::NetworkConfig TinyNetwork() {
  li::NetworkConfig c;
  c.channels = 8;
  c.hidden = 16;
  c.heads = {"ugv"};
  c.seed = 2;
  return c;
}

TEST(Training, A200StepTinyModelHalvesItsValidationLoss) {
  const auto& data = Data();
  const std::vector<li::ImuSequence> train(data.begin(), data.begin() + 2), validation(data.begin() + 2, data.end());
  li::InertialNetwork net(TinyNetwork());
  const li::TrainResult r = li::Train(net, train, validation, TinyOptions(200));
  ASSERT_EQ(r.val_mse.size(), 4u);
  // The issue's figure: the validation loss falls by at least 50 %.
  EXPECT_LE(r.best_val_mse, 0.5 * r.initial_val_mse)
      << "initial " << r.initial_val_mse << ", best " << r.best_val_mse << " at step " << r.best_step;
  // The weights kept are the best validation's.
  EXPECT_NEAR(li::ValidationMse(net, validation), r.best_val_mse, 1e-6 * r.best_val_mse);
}

TEST(Training, IsDeterministic) {
  const auto& data = Data();
  const std::vector<li::ImuSequence> train(data.begin(), data.begin() + 2), validation(data.begin() + 2, data.end());
  li::InertialNetwork a(TinyNetwork()), b(TinyNetwork());
  li::Train(a, train, validation, TinyOptions(20));
  li::Train(b, train, validation, TinyOptions(20));
  EXPECT_EQ(a.BaseWeights(), b.BaseWeights());
}

TEST(EvalImu, FlagsAModelWhoseCardNamesThisDatasetWithAnotherHash) {
  // eval-imu reads each model's card: trained on this dataset (by name) but
  // at another generator hash, its figures here are not those of its card.
  const fs::path p = WriteDataset(
      "gauntlet_dataset: 1\nname: d\nsequences:\n  - {scenario: s.yaml, split: validation}\n", ScenarioText("s", 1, 3.0));
  const fs::path dir = p.parent_path();
  const auto manifest = GenerateDataset(LoadDatasetSpec(p, TheCatalog()), TheCatalog(), dir / "data", {});
  li::InertialNetwork(TinyNetwork()).Save(dir / "old.pt");
  std::ofstream(dir / "old.json") << R"({"dataset": {"name": "d", "generator_hash": "0123456789abcdef"}})";
  li::InertialNetwork(TinyNetwork()).Save(dir / "fresh.pt");
  std::ofstream(dir / "fresh.json") << nlohmann::json{{"dataset", {{"name", "d"}, {"generator_hash", manifest["generator_hash"]}}}}.dump();
  li::InertialNetwork(TinyNetwork()).Save(dir / "other.pt");
  std::ofstream(dir / "other.json") << R"({"dataset": {"name": "another", "generator_hash": "0123456789abcdef"}})";
  ImuEvaluationRequest request;
  request.dataset_dir = dir / "data";
  request.splits = {"validation"};
  request.models = {{"old", dir / "old.pt"}, {"fresh", dir / "fresh.pt"}, {"other", dir / "other.pt"}};
  std::string table;
  const nlohmann::json out = EvaluateImuModels(request, &table);
  EXPECT_EQ(out["stale_models"], (nlohmann::json{{"old", "0123456789abcdef"}}));
  // A card that is not JSON is an error naming it.
  std::ofstream(dir / "old.json") << "{ not json";
  request.models = {{"old", dir / "old.pt"}};
  try {
    EvaluateImuModels(request, &table);
    ADD_FAILURE() << "an invalid card was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("old.json: the model card of"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gauntlet::harness
