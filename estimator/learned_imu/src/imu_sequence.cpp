#include "gauntlet/estimator/learned_imu/imu_sequence.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "gauntlet/core/error.h"

namespace gauntlet::estimator::learned_imu {

namespace {

constexpr const char* kHeader =
    "t_ns,w_x,w_y,w_z,a_x,a_y,a_z,est_qw,est_qx,est_qy,est_qz,bg_x,bg_y,bg_z,ba_x,ba_y,ba_z,"
    "p_x,p_y,p_z,qw,qx,qy,qz";
constexpr int kColumns = 24;

// Shortest text that reads back to the same double.
std::string Exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void BodyFrameInput(const SequenceSample& s, const Eigen::Matrix3d& R_BI, float* out) {
  const Eigen::Vector3d g_B = s.q_WB_est.toRotationMatrix().transpose() * GravityW();
  const Eigen::Vector3d w_B = R_BI * (s.w_I - s.b_g_I);
  const Eigen::Vector3d a_B = R_BI * (s.a_I - s.b_a_I) + g_B;
  const Eigen::Vector3d g_dir_B = g_B.normalized();
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<float>(w_B(i));
    out[3 + i] = static_cast<float>(a_B(i));
    out[6 + i] = static_cast<float>(g_dir_B(i));
  }
}

void WriteWindowColumn(const Eigen::Vector3d& w_I, const Eigen::Vector3d& a_I, const Eigen::Quaterniond& q_WB_est,
                       const Eigen::Vector3d& b_g_I, const Eigen::Vector3d& b_a_I, const Eigen::Matrix3d& R_BI,
                       int column, float* window) {
  SequenceSample s;
  s.w_I = w_I;
  s.a_I = a_I;
  s.q_WB_est = q_WB_est;
  s.b_g_I = b_g_I;
  s.b_a_I = b_a_I;
  float in[kChannels];
  BodyFrameInput(s, R_BI, in);
  for (int c = 0; c < kChannels; ++c) {
    window[static_cast<std::size_t>(c) * kWindowSamples + static_cast<std::size_t>(column)] = in[c];
  }
}

std::vector<float> SequenceInput(const ImuSequence& sequence) {
  const std::size_t n = sequence.samples.size();
  std::vector<float> out(static_cast<std::size_t>(kChannels) * n);
  const Eigen::Matrix3d R_BI = sequence.X_BI.rotation();
  float v[kChannels];
  for (std::size_t j = 0; j < n; ++j) {
    BodyFrameInput(sequence.samples[j], R_BI, v);
    for (int c = 0; c < kChannels; ++c) out[static_cast<std::size_t>(c) * n + j] = v[c];
  }
  return out;
}

Eigen::Vector3d WindowVelocityLabel(const ImuSequence& sequence, std::size_t a) {
  const SequenceSample& s0 = sequence.samples[a];
  const SequenceSample& s1 = sequence.samples[a + kWindowSamples];
  const double dt = ToSeconds(s1.t - s0.t);
  return s0.q_WB.toRotationMatrix().transpose() * (s1.p_WB - s0.p_WB) / dt;
}

void WriteSequenceCsv(const std::filesystem::path& path, const ImuSequence& sequence) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw RunError(path.string() + ": cannot be written");
  const Eigen::Quaterniond q_BI(sequence.X_BI.rotation());
  const Eigen::Vector3d p_BI = sequence.X_BI.translation();
  out << "# name: " << sequence.name << "\n# platform: " << sequence.platform << "\n# X_BI: " << Exact(p_BI.x())
      << " " << Exact(p_BI.y()) << " " << Exact(p_BI.z()) << " " << Exact(q_BI.w()) << " " << Exact(q_BI.x()) << " "
      << Exact(q_BI.y()) << " " << Exact(q_BI.z()) << "\n"
      << kHeader << "\n";
  for (const SequenceSample& s : sequence.samples) {
    out << s.t;
    const auto put3 = [&](const Eigen::Vector3d& v) {
      for (int i = 0; i < 3; ++i) out << ',' << Exact(v(i));
    };
    const auto putq = [&](const Eigen::Quaterniond& q) {
      out << ',' << Exact(q.w()) << ',' << Exact(q.x()) << ',' << Exact(q.y()) << ',' << Exact(q.z());
    };
    put3(s.w_I);
    put3(s.a_I);
    putq(s.q_WB_est);
    put3(s.b_g_I);
    put3(s.b_a_I);
    put3(s.p_WB);
    putq(s.q_WB);
    out << '\n';
  }
  out.close();
  if (!out) throw RunError(path.string() + ": write failed");
}

ImuSequence ReadSequenceCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot be read");
  ImuSequence seq;
  std::string line;
  int line_no = 0;
  bool header = false, have_extrinsic = false;
  const auto fail = [&](const std::string& rule) {
    throw InputError(path.string() + ":" + std::to_string(line_no) + ": " + rule);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line.rfind("# ", 0) == 0) {
      const auto colon = line.find(": ");
      if (colon == std::string::npos) fail("comment line without 'key: value'");
      const std::string key = line.substr(2, colon - 2), value = line.substr(colon + 2);
      if (key == "name") {
        seq.name = value;
      } else if (key == "platform") {
        seq.platform = value;
      } else if (key == "X_BI") {
        std::istringstream ss(value);
        double p[3], q[4];
        if (!(ss >> p[0] >> p[1] >> p[2] >> q[0] >> q[1] >> q[2] >> q[3])) fail("X_BI = " + value + ": must be 7 numbers");
        seq.X_BI = MakePose(Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized(), Eigen::Vector3d(p[0], p[1], p[2]));
        have_extrinsic = true;
      } else {
        fail("unknown key '" + key + "' (valid: name, platform, X_BI)");
      }
      continue;
    }
    if (!header) {
      if (line != kHeader) fail("header must be '" + std::string(kHeader) + "'");
      header = true;
      continue;
    }
    double v[kColumns];
    const char* p = line.c_str();
    for (int c = 0; c < kColumns; ++c) {
      char* end = nullptr;
      v[c] = std::strtod(p, &end);
      if (end == p) fail("column " + std::to_string(c + 1) + ": not a number");
      p = end;
      if (c + 1 < kColumns) {
        if (*p != ',') fail("expected " + std::to_string(kColumns) + " columns");
        ++p;
      } else if (*p != '\0') {
        fail("more than " + std::to_string(kColumns) + " columns");
      }
    }
    SequenceSample s;
    s.t = static_cast<Timestamp>(std::llround(v[0]));
    if (!seq.samples.empty() && s.t <= seq.samples.back().t) fail("t_ns must increase");
    s.w_I = {v[1], v[2], v[3]};
    s.a_I = {v[4], v[5], v[6]};
    s.q_WB_est = Eigen::Quaterniond(v[7], v[8], v[9], v[10]);
    s.b_g_I = {v[11], v[12], v[13]};
    s.b_a_I = {v[14], v[15], v[16]};
    s.p_WB = {v[17], v[18], v[19]};
    s.q_WB = Eigen::Quaterniond(v[20], v[21], v[22], v[23]);
    seq.samples.push_back(s);
  }
  if (!header) throw InputError(path.string() + ": no header line");
  if (seq.platform.empty()) throw InputError(path.string() + ": missing '# platform: ' line");
  if (!have_extrinsic) throw InputError(path.string() + ": missing '# X_BI: ' line");
  return seq;
}

}  // namespace gauntlet::estimator::learned_imu
