// The learned inertial odometry paper's claims, on the shipped weights, in
// simulation. The data are generated here from the shipped dataset files
// (datasets/learned_imu/dataset.yaml and atv.yaml), as `gauntlet dataset`
// does; the weights are those under assets/models/learned_imu/:
//  - the shared model beats the constant-speed predictor on the held-out
//    stop-and-go routes (the test split), each sequence streamed whole from
//    a zero state;
//  - on the unseen atv, LoRA adaptation on at most 60 s of data cuts the
//    ATE by at least half; the source domain's error then rises by at most
//    10 % with the adapters detached, and by more with full fine-tuning;
//  - eval-imu's per-platform rows are the means of its sequence rows.
// The shared model against the single-platform models is measured by
// `gauntlet eval-imu` (docs/learned-inertial-odometry.md) and not asserted
// here: on the quadrotor and the quadruped the shared model does not yet
// come within 10 % of the single-platform models.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gauntlet/harness/dataset.h"
#include "gauntlet/harness/imu_training.h"
#include "gauntlet/harness/runner.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kRoot = GAUNTLET_SOURCE_ROOT;
const fs::path kModels = kRoot / "assets" / "models" / "learned_imu";
const std::vector<std::string> kPlatforms = {"ugv", "quadrotor", "quadruped", "handheld"};

const fs::path& DataRoot() {
  static const fs::path root = [] {
    const fs::path p = fs::temp_directory_path() / ("gauntlet_imu_claims_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return root;
}

// The generated data go when the binary ends.
class RemoveData : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(DataRoot(), ec);
  }
};
const ::testing::Environment* const kRemoveData = ::testing::AddGlobalTestEnvironment(new RemoveData);

// Generates a shipped dataset file into the temporary folder, once.
const fs::path& Generated(const std::string& name) {
  static std::map<std::string, fs::path> dirs;
  auto it = dirs.find(name);
  if (it == dirs.end()) {
    const Catalog catalog = BuildCatalog();
    RunOptions options;
    options.threads = 2;
    const fs::path out = DataRoot() / name;
    GenerateDataset(LoadDatasetSpec(kRoot / "datasets" / "learned_imu" / (name + ".yaml"), catalog), catalog, out,
                    options);
    it = dirs.emplace(name, out).first;
  }
  return it->second;
}

const json& Evaluation() {
  static const json figures = [] {
    ImuEvaluationRequest request;
    request.dataset_dir = Generated("dataset");
    request.models.emplace_back("shared", kModels / "shared.pt");
    for (const auto& p : kPlatforms) request.models.emplace_back(p, kModels / (p + ".pt"));
    std::string table;
    json out = EvaluateImuModels(request, &table);
    std::printf("%s\n", table.c_str());
    return out;
  }();
  return figures;
}

TEST(LearnedImuClaims, SharedModelBeatsConstantSpeedOnHeldOutStopAndGo) {
  int held_out = 0;
  for (const auto& s : Evaluation()["sequences"]) {
    if (s["split"] != "test") continue;
    ++held_out;
    const double learned = s["models"]["shared"]["ate_m"].get<double>();
    const double constant = s["models"]["constant_velocity"]["ate_m"].get<double>();
    EXPECT_LT(learned, constant) << s["sequence"] << ": shared " << learned << " m, constant speed " << constant << " m";
  }
  EXPECT_GE(held_out, 2);
}

// eval-imu's platform rows (the paper's table) are the means of the
// platform's sequence rows, computed here by hand.
TEST(LearnedImuClaims, PlatformRowsAreTheMeansOfTheirSequences) {
  std::map<std::string, std::map<std::string, std::pair<double, int>>> sums;
  for (const auto& s : Evaluation()["sequences"]) {
    for (const auto& [label, f] : s["models"].items()) {
      auto& sum = sums[s["platform"].get<std::string>()][label];
      sum.first += f["ate_m"].get<double>();
      ++sum.second;
    }
  }
  ASSERT_EQ(sums.size(), 4u);
  for (const auto& [platform, by_label] : sums) {
    const json& row = Evaluation()["platforms"][platform]["models"];
    ASSERT_EQ(row.size(), by_label.size()) << platform;
    for (const auto& [label, sum] : by_label) {
      EXPECT_NEAR(row[label]["ate_m"].get<double>(), sum.first / sum.second, 1e-12) << platform << " " << label;
    }
  }
}

TEST(LearnedImuClaims, LoraOnSixtySecondsHalvesTheAtvErrorAndForgetsLessThanFullFineTuning) {
  AdaptationRequest request;
  request.model = kModels / "shared.pt";
  request.source_dir = Generated("dataset");
  request.target_dir = Generated("atv");
  // The documented experiment (docs/learned-inertial-odometry.md).
  request.head = "ugv";
  request.max_adapt_s = 60.0;
  request.learning_rate = 3e-3;
  request.steps = 2000;
  request.batch = 16;
  std::string table;
  const json r = AdaptationExperiment(request, &table);
  std::printf("%s\n", table.c_str());
  const json& rows = r["rows"];
  EXPECT_LE(r["request"]["adapt_s"].get<double>(), 60.0);
  EXPECT_LE(rows["lora"]["target_ate_m"].get<double>(), 0.5 * rows["pretrained"]["target_ate_m"].get<double>());
  EXPECT_LE(rows["lora"]["source_change_detached_pct"].get<double>(), 10.0);
  EXPECT_GT(rows["full"]["source_change_pct"].get<double>(), rows["lora"]["source_change_detached_pct"].get<double>());
}

}  // namespace
}  // namespace gauntlet::harness
