// The shipped learned inertial odometry weights and their card:
//  - the card's generator hash is the dataset file's current one (else the
//    weights were trained on data the harness no longer produces: stale);
//  - the weights load, have a head per platform of the dataset, and match
//    the card's network.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/harness/dataset.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
namespace li = estimator::learned_imu;

const fs::path kRoot = GAUNTLET_SOURCE_ROOT;
const fs::path kModels = kRoot / "assets" / "models" / "learned_imu";

nlohmann::json ReadCard(const std::string& name) {
  std::ifstream in(kModels / (name + ".json"));
  EXPECT_TRUE(in.good()) << "missing model card " << (kModels / (name + ".json")).string();
  return nlohmann::json::parse(in);
}

// The generator hash of a dataset file (relative to the source root), once
// per file for the whole binary: it simulates every scenario's probe.
const std::string& HashNow(const std::string& dataset_file) {
  static std::map<std::string, std::string> hashes;
  auto it = hashes.find(dataset_file);
  if (it == hashes.end()) {
    const Catalog catalog = BuildCatalog();
    it = hashes.emplace(dataset_file, DatasetGeneratorHash(LoadDatasetSpec(kRoot / dataset_file, catalog), catalog))
             .first;
  }
  return it->second;
}

class ShippedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedModel, CardMatchesTheDataGenerator) {
  const nlohmann::json card = ReadCard(GetParam());
  const std::string dataset_file = card["dataset"]["dataset_file"].get<std::string>();
  const std::string& now = HashNow(dataset_file);
  const std::string trained = card["dataset"]["generator_hash"].get<std::string>();
  EXPECT_EQ(now, trained) << "stale weights: " << (kModels / card["weights"].get<std::string>()).string()
                          << " were trained on data of generator hash " << trained << ", but " << dataset_file
                          << " now generates data of hash " << now
                          << " (a scenario, a world, the physics, a driver or the IMU model changed). "
                             "Regenerate and retrain with the card's command after `gauntlet dataset "
                          << dataset_file << " --out DIR`: " << card["command"].get<std::string>();
}

TEST_P(ShippedModel, LoadsWithTheCardsNetwork) {
  const nlohmann::json card = ReadCard(GetParam());
  const li::InertialNetwork net = li::InertialNetwork::Load(kModels / card["weights"].get<std::string>());
  EXPECT_EQ(net.config().heads, card["network"]["heads"].get<std::vector<std::string>>());
  EXPECT_EQ(net.config().channels, card["network"]["channels"].get<int>());
  EXPECT_EQ(net.config().hidden, card["network"]["hidden"].get<int>());
  EXPECT_EQ(net.ParameterCount(), card["network"]["parameters"].get<std::int64_t>());
  EXPECT_FALSE(net.has_lora());
}

// The shared model the estimator loads by default, and one model per
// platform, trained on that platform's data alone, for comparison.
INSTANTIATE_TEST_SUITE_P(Models, ShippedModel,
                         ::testing::Values("shared", "ugv", "quadrotor", "quadruped", "handheld"));

}  // namespace
}  // namespace gauntlet::harness
