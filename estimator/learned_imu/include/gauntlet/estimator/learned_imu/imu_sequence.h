// The learned inertial odometry's data: an IMU stream with, per sample, what
// an estimator believed (attitude and biases, the network's only view of
// gravity and bias) and, for training and evaluation only, the true pose.
// The network's input is body-frame IMU data with gravity and biases removed
// by the estimator's attitude and biases (never the truth), and its label
// the body-frame velocity over each window, from the truth.
//
// Windows are 1 s of 200 Hz samples, consecutive and not overlapping, one
// LSTM step each, as the paper's network table. Window j of a sequence
// starting at sample s holds samples [s + jN, s + (j+1)N); its label is the
// displacement from sample s + jN to sample s + (j+1)N in the body frame of
// its first sample, over N Δt:
//   v_j = R_WB(t_a)ᵀ (p_WB(t_b) − p_WB(t_a)) / (t_b − t_a).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"

namespace gauntlet::estimator::learned_imu {

inline constexpr int kWindowSamples = 200;  // samples per window (1 s at 200 Hz)
inline constexpr int kChannels = 9;         // ω_B (rad/s), a_B (m/s²), ĝ_B (unit)
inline constexpr double kSampleRateHz = 200.0;

// One IMU sample with the estimator's belief at its time and the truth.
struct SequenceSample {
  Timestamp t = 0;                                    // ns
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();      // measured angular rate, rad/s, IMU frame
  Eigen::Vector3d a_I = Eigen::Vector3d::Zero();      // measured specific force, m/s², IMU frame
  Eigen::Quaterniond q_WB_est = Eigen::Quaterniond::Identity();  // estimator's body attitude
  Eigen::Vector3d b_g_I = Eigen::Vector3d::Zero();    // estimator's gyro bias, rad/s
  Eigen::Vector3d b_a_I = Eigen::Vector3d::Zero();    // estimator's accel bias, m/s²
  // Truth: labels and evaluation only, never a network input.
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();     // m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

// One recorded run: a platform's IMU stream at 200 Hz.
struct ImuSequence {
  std::string name;      // "<scenario>/<seed>"
  std::string platform;  // selects the network head
  Pose X_BI = Pose::Identity();  // IMU in body (calibration)
  std::vector<SequenceSample> samples;
};

// The network input of one sample, body frame:
//   ω_B = R_BI (ω_I − b_g),   a_B = R_BI (a_I − b_a) + R_WB,estᵀ g_W,
//   ĝ_B = R_WB,estᵀ g_W / |g_W|,
// that is the angular rate and the linear acceleration of the body (the
// lever arm of the IMU is left to the network) and the direction of gravity
// in the body, the estimator's attitude as the network sees it (the attitude
// encoding of AirIO, Qiu et al. 2025). Removing gravity removes the tilt
// from a_B; ĝ_B gives it back, and a multirotor's tilt holds its airspeed
// against the rotor drag. Writes kChannels values.
void BodyFrameInput(const SequenceSample& s, const Eigen::Matrix3d& R_BI, float* out);

// BodyFrameInput of one IMU sample (w_I, a_I) with the estimator's attitude
// and biases, written as sample `column` of a channel-major window
// (kChannels rows of kWindowSamples floats), as the estimators stream it.
void WriteWindowColumn(const Eigen::Vector3d& w_I, const Eigen::Vector3d& a_I, const Eigen::Quaterniond& q_WB_est,
                       const Eigen::Vector3d& b_g_I, const Eigen::Vector3d& b_a_I, const Eigen::Matrix3d& R_BI,
                       int column, float* window);

// The network input of a whole sequence, channel-major: kChannels rows of
// samples.size() floats (row c is channel c over time).
std::vector<float> SequenceInput(const ImuSequence& sequence);

// The label of the window of samples [a, a + kWindowSamples): the body-frame
// velocity of the header's equation, from the truth. Requires
// a + kWindowSamples < samples.size().
Eigen::Vector3d WindowVelocityLabel(const ImuSequence& sequence, std::size_t a);

// Reads and writes a sequence as CSV (one header line, then one row per
// sample: t_ns, w_I, a_I, q_WB_est (w x y z), b_g_I, b_a_I, p_WB, q_WB
// (w x y z)); the name, platform and X_BI go in `# key: value` comment lines
// before the header. Read throws InputError naming the file and line.
void WriteSequenceCsv(const std::filesystem::path& path, const ImuSequence& sequence);
ImuSequence ReadSequenceCsv(const std::filesystem::path& path);

}  // namespace gauntlet::estimator::learned_imu
