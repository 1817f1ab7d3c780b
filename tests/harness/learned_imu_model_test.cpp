// The shipped learned inertial odometry weights and their card:
//  - the card's generator hash is the dataset file's current one (else the
//    weights were trained on data the harness no longer produces: stale);
//  - the weights load, have a head per platform of the dataset, and match
//    the card's network.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

class ShippedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedModel, CardMatchesTheDataGenerator) {
  const nlohmann::json card = ReadCard(GetParam());
  const std::string dataset_file = card["dataset"]["dataset_file"].get<std::string>();
  const Catalog catalog = BuildCatalog();
  const std::string now = DatasetGeneratorHash(LoadDatasetSpec(kRoot / dataset_file, catalog), catalog);
  const std::string trained = card["dataset"]["generator_hash"].get<std::string>();
  EXPECT_EQ(now, trained) << "stale weights: " << (kModels / card["weights"].get<std::string>()).string()
                          << " were trained on data of generator hash " << trained << ", but " << dataset_file
                          << " now generates data of hash " << now
                          << " (a scenario, the physics, the IMU model or the attitude source changed). "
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

INSTANTIATE_TEST_SUITE_P(Models, ShippedModel, ::testing::Values("shared"));

}  // namespace
}  // namespace gauntlet::harness
