// The learned inertial odometry's data preparation, network and adapters,
// against closed forms and exact identities:
//  - the body-frame input removes gravity and biases with the estimator's
//    attitude (a robot at rest reads zero linear acceleration), and the label
//    is the displacement in the body frame of the window's start;
//  - a sequence survives its CSV bit for bit;
//  - with LoRA's B = 0 the network's output is bit-identical to the base
//    model's; adaptation leaves W0 untouched; the adapters hold Σ r (d + k)
//    parameters; full fine-tuning moves W0;
//  - a saved network loads back to the same outputs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <random>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/learned_inertial_engine.h"
#include "gauntlet/estimator/learned_inertial_odometry.h"
#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/estimator/learned_imu/training.h"

namespace gauntlet::estimator::learned_imu {
namespace {

// A sequence whose body moves at constant body-frame velocity v_B while
// yawing at a constant rate, level, with the estimator told the truth but
// for a known bias: the labels have a closed form.
ImuSequence ConstantTurn(std::size_t samples, const Eigen::Vector3d& v_B, double yaw_rate) {
  ImuSequence seq;
  seq.name = "turn/1";
  seq.platform = "ugv";
  const double dt = 1.0 / kSampleRateHz;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < samples; ++j) {
    const double yaw = yaw_rate * dt * static_cast<double>(j);
    SequenceSample s;
    s.t = static_cast<Timestamp>(j) * 5'000'000;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    s.q_WB_est = s.q_WB;
    s.p_WB = p;
    s.w_I = {0.0, 0.0, yaw_rate};
    s.a_I = Eigen::Vector3d(-yaw_rate * v_B.y(), yaw_rate * v_B.x(), kGravity);  // centripetal + gravity
    seq.samples.push_back(s);
    // Exact integration of a constant body velocity under constant yaw rate.
    if (std::abs(yaw_rate) > 0) {
      const double y1 = yaw + yaw_rate * dt;
      const Eigen::Vector2d a(std::sin(y1) - std::sin(yaw), -(std::cos(y1) - std::cos(yaw)));
      const Eigen::Vector2d b(std::cos(y1) - std::cos(yaw), std::sin(y1) - std::sin(yaw));
      p.head<2>() += (v_B.x() * a + v_B.y() * b) / yaw_rate;
    } else {
      p.head<2>() += v_B.head<2>() * dt;
    }
    p.z() += v_B.z() * dt;
  }
  return seq;
}

// A window of random IMU-like values, channel-major.
std::vector<float> RandomWindow(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::vector<float> w(static_cast<std::size_t>(kChannels) * kWindowSamples);
  for (auto& x : w) x = n(rng);
  return w;
}

NetworkConfig SmallConfig() {
  NetworkConfig c;
  c.channels = 8;
  c.hidden = 16;
  c.heads = {"ugv", "quadrotor"};
  c.seed = 3;
  return c;
}

bool SameBits(const VelocityPrediction& a, const VelocityPrediction& b) {
  for (int i = 0; i < 3; ++i) {
    if (std::memcmp(&a.v_B(i), &b.v_B(i), sizeof(double)) != 0) return false;
    if (std::memcmp(&a.log_var(i), &b.log_var(i), sizeof(double)) != 0) return false;
  }
  return true;
}

TEST(BodyFrameInput, ARobotAtRestReadsZeroLinearAcceleration) {
  // Tilted by 20° roll and 10° pitch, the IMU mounted yawed 90° and rolled
  // 180° in the body: the accelerometer reads R_IB R_WBᵀ (0 0 g) plus its bias.
  const Eigen::Matrix3d R_WB = FromRollPitchYaw(0.35, 0.17, 1.0);
  const Eigen::Matrix3d R_BI = FromRollPitchYaw(M_PI, 0.0, M_PI / 2);
  SequenceSample s;
  s.q_WB_est = Eigen::Quaterniond(R_WB);
  s.b_g_I = {0.01, -0.02, 0.03};
  s.b_a_I = {0.1, 0.2, -0.3};
  s.a_I = R_BI.transpose() * R_WB.transpose() * Eigen::Vector3d(0, 0, kGravity) + s.b_a_I;
  s.w_I = R_BI.transpose() * Eigen::Vector3d(0.5, -0.25, 1.0) + s.b_g_I;
  float out[kChannels];
  BodyFrameInput(s, R_BI, out);
  // Float rounding of values up to 10: 1e-6 relative, so 1e-5 absolute.
  EXPECT_NEAR(out[0], 0.5, 1e-6);
  EXPECT_NEAR(out[1], -0.25, 1e-6);
  EXPECT_NEAR(out[2], 1.0, 1e-6);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(out[i], 0.0, 1e-5) << "channel " << i;
  // The gravity direction in the body: R_WBᵀ (0 0 −1), unit, from the
  // estimator's attitude (float rounding of unit values: 1e-6).
  const Eigen::Vector3d g_B = R_WB.transpose() * Eigen::Vector3d(0, 0, -1);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[6 + i], g_B(i), 1e-6) << "channel " << 6 + i;
}

TEST(WindowVelocityLabel, IsTheDisplacementInTheStartBodyFrameOverTheWindow) {
  // Straight at (1.5, 0.2, 0) m/s: the label is v_B exactly.
  const ImuSequence straight = ConstantTurn(3 * kWindowSamples, {1.5, 0.2, 0.0}, 0.0);
  const Eigen::Vector3d v = WindowVelocityLabel(straight, 17);
  EXPECT_NEAR(v.x(), 1.5, 1e-12);
  EXPECT_NEAR(v.y(), 0.2, 1e-12);
  // Turning at ω = 0.5 rad/s at 2 m/s forward: over T = 1 s the chord in the
  // start frame is (v/ω)(sin ωT, 1 − cos ωT), divided by T.
  const double w = 0.5;
  const ImuSequence turn = ConstantTurn(3 * kWindowSamples, {2.0, 0.0, 0.0}, w);
  const Eigen::Vector3d u = WindowVelocityLabel(turn, kWindowSamples);
  EXPECT_NEAR(u.x(), 2.0 / w * std::sin(w), 1e-9);
  EXPECT_NEAR(u.y(), 2.0 / w * (1.0 - std::cos(w)), 1e-9);
  EXPECT_NEAR(u.z(), 0.0, 1e-12);
}

TEST(SequenceCsv, RoundTripsBitForBit) {
  ImuSequence seq = ConstantTurn(50, {1.0, 0.0, 0.1}, 0.3);
  seq.X_BI = MakePose(FromRollPitchYaw(0.1, -0.2, 0.3), Eigen::Vector3d(0.1, -0.05, 0.2));
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& s : seq.samples) {
    s.b_g_I = {n(rng) * 1e-3, n(rng) * 1e-3, n(rng) * 1e-3};
    s.b_a_I = {n(rng) * 1e-2, n(rng) * 1e-2, n(rng) * 1e-2};
    s.w_I += Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.01;
  }
  const auto path = std::filesystem::temp_directory_path() / "gauntlet_learned_imu_seq.csv";
  WriteSequenceCsv(path, seq);
  const ImuSequence back = ReadSequenceCsv(path);
  EXPECT_EQ(back.name, seq.name);
  EXPECT_EQ(back.platform, seq.platform);
  EXPECT_TRUE(back.X_BI.isApprox(seq.X_BI, 1e-15));
  ASSERT_EQ(back.samples.size(), seq.samples.size());
  for (std::size_t j = 0; j < seq.samples.size(); ++j) {
    const auto& a = seq.samples[j];
    const auto& b = back.samples[j];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.w_I, b.w_I);
    EXPECT_EQ(a.a_I, b.a_I);
    EXPECT_EQ(a.b_g_I, b.b_g_I);
    EXPECT_EQ(a.b_a_I, b.b_a_I);
    EXPECT_EQ(a.p_WB, b.p_WB);
    EXPECT_EQ(a.q_WB.coeffs(), b.q_WB.coeffs());
    EXPECT_EQ(a.q_WB_est.coeffs(), b.q_WB_est.coeffs());
  }
  std::filesystem::remove(path);
}

TEST(SequenceCsv, BadRowsNameFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "gauntlet_learned_imu_bad.csv";
  WriteSequenceCsv(path, ConstantTurn(3, {1.0, 0.0, 0.0}, 0.0));
  {
    std::ofstream out(path, std::ios::app);
    out << "15000000,1,2,3\n";
  }
  try {
    ReadSequenceCsv(path);
    FAIL() << "a short row must be rejected";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":8:"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(InertialNetwork, HasTheDocumentedShapeAndNoHeadForAnUnknownPlatform) {
  InertialNetwork net(SmallConfig());
  // By hand from the layer list in inertial_network.h (9 input channels,
  // C = 8, H = 16, 2 heads):
  const std::int64_t C = 8, H = 16;
  const std::int64_t stem = C * 9 * 7 + C;
  const std::int64_t block1 = 2 * (C * C * 3 + C);
  const std::int64_t block2 = (2 * C * C * 3 + 2 * C) + (2 * C * 2 * C * 3 + 2 * C) + (2 * C * C + 2 * C);
  const std::int64_t block3 = 2 * (2 * C * 2 * C * 3 + 2 * C) + (2 * C * 2 * C + 2 * C);  // + projection (stride 2)
  const std::int64_t lstm = (4 * H * 2 * C + 4 * H) + 4 * H * H;
  const std::int64_t heads = 2 * (6 * H + 6);
  EXPECT_EQ(net.ParameterCount(), stem + block1 + block2 + block3 + lstm + heads);
  EXPECT_EQ(net.TrainableCount(TrainableSet::kAll), net.ParameterCount());
  EXPECT_EQ(net.HeadIndex("quadrotor"), 1);
  EXPECT_THROW(net.HeadIndex("atv"), InputError);
}

TEST(InertialNetwork, LoraHoldsRTimesDPlusKParametersPerWeight) {
  InertialNetwork net(SmallConfig());
  const int r = 2;
  net.AddLora(r, 4.0, 11);
  // Σ r (d + k) over every weight: d its output size, k its input size (in × kernel).
  const std::int64_t C = 8, H = 16;
  const std::vector<std::pair<std::int64_t, std::int64_t>> dk = {
      {C, 9 * 7},                                                // stem (9 input channels)
      {C, C * 3},         {C, C * 3},                            // block1
      {2 * C, C * 3},     {2 * C, 2 * C * 3}, {2 * C, C},        // block2 + projection
      {2 * C, 2 * C * 3}, {2 * C, 2 * C * 3}, {2 * C, 2 * C},    // block3 + projection
      {4 * H, 2 * C},     {4 * H, H},                            // LSTM
      {6, H},             {6, H}};                               // heads
  std::int64_t expected = 0;
  for (const auto& [d, k] : dk) expected += r * (d + k);
  EXPECT_EQ(net.TrainableCount(TrainableSet::kLora), expected);
}

TEST(InertialNetwork, WithBZeroTheOutputIsBitIdenticalToTheBaseModel) {
  InertialNetwork base(SmallConfig());
  InertialNetwork adapted = base.Clone();
  adapted.AddLora(4, 8.0, 21);
  std::mt19937 rng(1);
  // Five windows with the LSTM state carried: every output the same bits.
  for (int k = 0; k < 5; ++k) {
    const std::vector<float> w = RandomWindow(rng);
    const VelocityPrediction a = base.Step(w.data(), k % 2);
    const VelocityPrediction b = adapted.Step(w.data(), k % 2);
    EXPECT_TRUE(SameBits(a, b)) << "window " << k;
  }
}

// Adapts a copy of `net` on windows labelled with a fixed velocity, 20 steps.
std::vector<double> Adapt(InertialNetwork& net, TrainableSet set) {
  std::mt19937 rng(9);
  OnlineAdapter adapter(net, set, 1e-2);
  for (int k = 0; k < 16; ++k) {
    const std::vector<float> w = RandomWindow(rng);
    net.Step(w.data(), 0);
    adapter.Record(w.data(), 0, Eigen::Vector3d(2.0, 0.0, 0.0));
  }
  std::vector<double> losses;
  for (int i = 0; i < 20; ++i) losses.push_back(adapter.Step(8));
  return losses;
}

TEST(OnlineAdapter, LoraAdaptationLearnsAndLeavesW0Untouched) {
  InertialNetwork net(SmallConfig());
  net.AddLora(2, 4.0, 5);
  const std::vector<float> w0 = net.BaseWeights();
  const std::vector<double> losses = Adapt(net, TrainableSet::kLora);
  EXPECT_EQ(net.BaseWeights(), w0);  // every base weight and bias, exactly
  // The adapters do learn: the loss on the recorded windows falls.
  EXPECT_LT(losses.back(), 0.5 * losses.front());
}

TEST(OnlineAdapter, RemovingTheAdaptersAfterAdaptationGivesTheBaseModelBitForBit) {
  InertialNetwork base(SmallConfig());
  InertialNetwork net = base.Clone();
  net.AddLora(2, 4.0, 5);
  Adapt(net, TrainableSet::kLora);
  net.RemoveLora();
  EXPECT_FALSE(net.has_lora());
  std::mt19937 rng(6);
  base.ResetState();
  net.ResetState();
  for (int k = 0; k < 3; ++k) {
    const std::vector<float> w = RandomWindow(rng);
    EXPECT_TRUE(SameBits(base.Step(w.data(), 1), net.Step(w.data(), 1))) << "window " << k;
  }
}

TEST(OnlineAdapter, FullFineTuningMovesW0) {
  InertialNetwork net(SmallConfig());
  const std::vector<float> w0 = net.BaseWeights();
  const std::vector<double> losses = Adapt(net, TrainableSet::kAll);
  EXPECT_NE(net.BaseWeights(), w0);
  EXPECT_LT(losses.back(), 0.5 * losses.front());
}

TEST(OnlineAdapter, LoraNeedsAdapters) {
  InertialNetwork net(SmallConfig());
  EXPECT_THROW(OnlineAdapter(net, TrainableSet::kLora, 1e-3), InputError);
}

TEST(InertialNetwork, MergedAdaptersGiveTheAdaptedOutputs) {
  InertialNetwork net(SmallConfig());
  net.AddLora(2, 4.0, 5);
  Adapt(net, TrainableSet::kLora);
  InertialNetwork merged = net.Clone();
  merged.MergeLora();
  EXPECT_FALSE(merged.has_lora());
  std::mt19937 rng(4);
  net.ResetState();
  merged.ResetState();
  for (int k = 0; k < 3; ++k) {
    const std::vector<float> w = RandomWindow(rng);
    const VelocityPrediction a = net.Step(w.data(), 0), b = merged.Step(w.data(), 0);
    // W0 + ΔW formed once in float either way; the products differ by float
    // rounding of the sum only (1e-5 relative on O(1) outputs).
    EXPECT_LT((a.v_B - b.v_B).norm(), 1e-4);
  }
}

TEST(InertialNetwork, SavedAndLoadedGivesTheSameOutputs) {
  InertialNetwork net(SmallConfig());
  net.AddLora(2, 4.0, 5);
  Adapt(net, TrainableSet::kLora);
  const auto path = std::filesystem::temp_directory_path() / "gauntlet_inertial_network.pt";
  net.Save(path);
  InertialNetwork back = InertialNetwork::Load(path);
  EXPECT_TRUE(back.has_lora());
  EXPECT_EQ(back.config().heads, net.config().heads);
  EXPECT_EQ(back.BaseWeights(), net.BaseWeights());
  std::mt19937 rng(8);
  net.ResetState();
  for (int k = 0; k < 3; ++k) {
    const std::vector<float> w = RandomWindow(rng);
    EXPECT_TRUE(SameBits(net.Step(w.data(), 1), back.Step(w.data(), 1))) << "window " << k;
  }
  std::filesystem::remove(path);
}

TEST(InertialNetwork, LoadRejectsWhatIsNotANetwork) {
  const auto path = std::filesystem::temp_directory_path() / "gauntlet_not_a_network.pt";
  {
    std::ofstream out(path);
    out << "hello";
  }
  EXPECT_THROW(InertialNetwork::Load(path), InputError);
  EXPECT_THROW(InertialNetwork::Load(path.string() + ".missing"), InputError);
  std::filesystem::remove(path);
}

TEST(SequenceFigures, PerfectVelocitiesRetraceThePathAndABiasedOneDriftsByItsError) {
  // Turning at 0.3 rad/s at 1.5 m/s for 4 windows: the labels integrated
  // with the (true) attitude give back the true window ends.
  const ImuSequence turn = ConstantTurn(4 * kWindowSamples + 1, {1.5, 0.0, 0.0}, 0.3);
  std::vector<WindowEstimate> windows;
  for (std::size_t a = 0; a + kWindowSamples < turn.samples.size(); a += kWindowSamples) {
    WindowEstimate w;
    w.first_sample = a;
    w.label = WindowVelocityLabel(turn, a);
    w.prediction.v_B = w.label;
    windows.push_back(w);
  }
  const SequenceFigures f = FiguresOf(turn, windows);
  EXPECT_EQ(f.windows, 4u);
  EXPECT_NEAR(f.ate_m, 0.0, 1e-9);
  EXPECT_NEAR(f.duration_s, 4.0, 1e-12);
  // Chords of 1 s arcs of radius 5 m: 2 r sin(ωT/2) each.
  EXPECT_NEAR(f.distance_m, 4 * 2 * 5.0 * std::sin(0.15), 1e-9);
  // Straight at 1 m/s, predicted 1.1 m/s: the error grows 0.1 m per window,
  // 0.4 m at the end of 4 windows, RMSE sqrt((0.01 + 0.04 + 0.09 + 0.16) / 4).
  const ImuSequence straight = ConstantTurn(4 * kWindowSamples + 1, {1.0, 0.0, 0.0}, 0.0);
  const SequenceFigures g = EvaluateConstantVelocity(straight, {1.1, 0.0, 0.0});
  EXPECT_NEAR(g.end_error_m, 0.4, 1e-9);
  EXPECT_NEAR(g.ate_m, std::sqrt(0.3 / 4), 1e-9);
  EXPECT_NEAR(g.drift_pct, 10.0, 1e-7);
  EXPECT_NEAR(g.velocity_rmse_mps, 0.1, 1e-9);
  EXPECT_NEAR(MeanWindowVelocity({straight}).x(), 1.0, 1e-12);
}

// The fusion's learned engine: a small network saved to a file, the
// engine's windows against the network run by hand on the same input.
class LearnedEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One file per test process: ctest runs the tests in parallel.
    path_ = std::filesystem::temp_directory_path() /
            ("gauntlet_learned_engine_test." + std::to_string(::getpid()) + "." +
             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".pt");
    InertialNetwork(SmallConfig()).Save(path_);
    context_.platform = "ugv";
    context_.imu_rate_hz = 200.0;
    params_.model = path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  std::filesystem::path path_;
  EstimatorContext context_;
  LearnedEngineParams params_;
};

// Samples of the ConstantTurn sequence as the IMU messages the fusion sees.
ImuSample ImuOf(const SequenceSample& s) {
  ImuSample m;
  m.t = s.t;
  m.w_I = s.w_I;
  m.a_I = s.a_I;
  return m;
}

TEST_F(LearnedEngineTest, AWindowEndsAtItsTwoHundredAndFirstSampleWithTheNetworksPrediction) {
  const ImuSequence seq = ConstantTurn(2 * kWindowSamples + 1, Eigen::Vector3d(1.0, 0.0, 0.0), 0.2);
  // Adapters on (B = 0): the engine's output is the base network's, bit
  // for bit; the network is run by hand on the same input.
  LearnedInertialEngine engine(params_, context_, "estimators.so.params");
  InertialNetwork reference = InertialNetwork::Load(path_);
  const std::vector<float> input = SequenceInput(seq);
  const std::size_t n = seq.samples.size();
  int windows = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const SequenceSample& s = seq.samples[j];
    const Pose X_WB = MakePose(s.q_WB.toRotationMatrix(), s.p_WB);
    const std::optional<LearnedWindow> w = engine.Add(ImuOf(s), X_WB, s.b_g_I, s.b_a_I);
    if (j == 0 || j % kWindowSamples != 0) {
      EXPECT_FALSE(w.has_value()) << "sample " << j;
      continue;
    }
    ASSERT_TRUE(w.has_value()) << "sample " << j;
    ++windows;
    const std::size_t a = j - kWindowSamples;
    EXPECT_EQ(w->t_a, seq.samples[a].t);
    EXPECT_EQ(w->t_b, s.t);
    EXPECT_TRUE(w->X_WB_a.translation().isApprox(seq.samples[a].p_WB, 0.0));
    std::vector<float> window(static_cast<std::size_t>(kChannels) * kWindowSamples);
    for (int c = 0; c < kChannels; ++c) {
      for (int k = 0; k < kWindowSamples; ++k) {
        window[static_cast<std::size_t>(c * kWindowSamples + k)] = input[static_cast<std::size_t>(c) * n + a + k];
      }
    }
    const VelocityPrediction p = reference.Step(window.data(), 0);
    EXPECT_EQ(w->v_B, p.v_B) << "window " << windows;
    EXPECT_EQ(w->variance_B, Eigen::Vector3d(p.log_var.array().exp().matrix()));
  }
  EXPECT_EQ(windows, 2);
}

TEST_F(LearnedEngineTest, AdaptationStepsStartOnceEnoughWindowsAreLabelledAndOncePerWindow) {
  params_.min_windows = 3;
  params_.batch = 2;
  params_.capacity = 4;
  LearnedInertialEngine engine(params_, context_, "p");
  const ImuSequence seq = ConstantTurn(5 * kWindowSamples + 1, Eigen::Vector3d(1.0, 0.0, 0.0), 0.0);
  std::vector<bool> stepped;
  for (const SequenceSample& s : seq.samples) {
    if (engine.Add(ImuOf(s), MakePose(s.q_WB.toRotationMatrix(), s.p_WB), s.b_g_I, s.b_a_I)) {
      const std::optional<double> loss = engine.Label(Eigen::Vector3d(1.0, 0.0, 0.0));
      stepped.push_back(loss.has_value());
      if (loss) {
        EXPECT_TRUE(std::isfinite(*loss));
      }
      EXPECT_FALSE(engine.Label(Eigen::Vector3d(1.0, 0.0, 0.0)).has_value());  // once per window
    }
  }
  EXPECT_EQ(stepped, (std::vector<bool>{false, false, true, true, true}));
  EXPECT_EQ(engine.adaptation_steps(), 3);

  params_.adapt = false;
  LearnedInertialEngine frozen(params_, context_, "p");
  for (const SequenceSample& s : seq.samples) {
    if (frozen.Add(ImuOf(s), MakePose(s.q_WB.toRotationMatrix(), s.p_WB), s.b_g_I, s.b_a_I)) {
      EXPECT_FALSE(frozen.Label(Eigen::Vector3d(1.0, 0.0, 0.0)).has_value());
    }
  }
}

TEST_F(LearnedEngineTest, TheLearnedImuEstimatorRejectsAnImuNotAt200Hz) {
  // Its windows are 200 samples: at 400 Hz each would cover 0.5 s, and the
  // network would read every speed as half.
  LearnedImuParams params;
  params.model = path_.string();
  context_.imu_rate_hz = 400.0;
  try {
    LearnedInertialOdometry estimator("l", params, context_);
    FAIL() << "a 400 Hz IMU was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("400 Hz"), std::string::npos) << e.what();
  }
  context_.imu_rate_hz = 200.0;
  EXPECT_NO_THROW(LearnedInertialOdometry("l", params, context_));
}

TEST_F(LearnedEngineTest, RejectsAnImuNotAt200HzAndBadParametersByName) {
  context_.imu_rate_hz = 100.0;
  try {
    LearnedInertialEngine engine(params_, context_, "estimators.so.params");
    FAIL() << "a 100 Hz IMU was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.so.params.learned_inertial"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("100 Hz"), std::string::npos) << e.what();
  }
  context_.imu_rate_hz = 200.0;
  params_.batch = 0;
  EXPECT_THROW(LearnedInertialEngine(params_, context_, "p"), InputError);
  params_.batch = 32;
  context_.platform = "boat";
  try {
    LearnedInertialEngine engine(params_, context_, "estimators.so.params");
    FAIL() << "a platform without a head was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.so.params.learned_head"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gauntlet::estimator::learned_imu
