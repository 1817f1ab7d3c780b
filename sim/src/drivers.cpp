#include "drivers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/sim/world_info.h"

namespace gauntlet::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// Rigid state of a free body read from mjData.
struct BodyState {
  Eigen::Vector3d p_W;   // body origin, m
  Eigen::Matrix3d R_WB;
  Eigen::Vector3d v_W;   // body origin velocity, m/s
  Eigen::Vector3d w_W;   // angular velocity, rad/s, world frame
};

BodyState ReadBody(const mjModel* m, const mjData* d, int body) {
  BodyState s;
  s.p_W = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
  s.R_WB = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  // mjOBJ_XBODY: velocity of the body frame's origin (mjOBJ_BODY would be
  // the centre of mass in the inertial frame).
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_XBODY, body, vel, 0);
  s.w_W = {vel[0], vel[1], vel[2]};
  s.v_W = {vel[3], vel[4], vel[5]};
  return s;
}

int ActuatorId(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
  if (id < 0) throw RunError("platform model has no actuator '" + name + "'");
  return id;
}

// Inertia about the body's centre of mass, in the body frame.
Eigen::Matrix3d BodyInertia(const mjModel* m, int body) {
  const Eigen::Vector3d diag(m->body_inertia[3 * body], m->body_inertia[3 * body + 1],
                             m->body_inertia[3 * body + 2]);
  const mjtNum* q = m->body_iquat + 4 * body;
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  return R * diag.asDiagonal() * R.transpose();
}

// Wrench that drives a free body to a reference pose (PD with feedforward),
// applied at the centre of mass, world frame.
void ApplyGuidingWrench(const mjModel* m, mjData* d, int body, double mass,
                        const Eigen::Matrix3d& J_B, const Eigen::Vector3d& p_ref,
                        const Eigen::Vector3d& v_ref, const Eigen::Vector3d& a_ref,
                        const Eigen::Matrix3d& R_ref, const Eigen::Vector3d& w_ref_W,
                        const Eigen::Vector3d& kp, const Eigen::Vector3d& kd, double kr,
                        double kw, double gravity_share) {
  const BodyState s = ReadBody(m, d, body);
  const Eigen::Vector3d com = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * body);
  const Eigen::Vector3d r = com - s.p_W;
  // Velocity of the centre of mass from that of the origin.
  const Eigen::Vector3d v_com = s.v_W + s.w_W.cross(r);
  const Eigen::Vector3d p_com_ref = p_ref + R_ref * (s.R_WB.transpose() * r);
  const Eigen::Vector3d e_p = p_com_ref - com;
  const Eigen::Vector3d e_v = v_ref - v_com;
  Eigen::Vector3d force = mass * (a_ref + kp.cwiseProduct(e_p) + kd.cwiseProduct(e_v));
  force.z() += gravity_share * mass * kGravity;
  const Eigen::Vector3d e_R = LogSO3(R_ref * s.R_WB.transpose());
  const Eigen::Matrix3d J_W = s.R_WB * J_B * s.R_WB.transpose();
  const Eigen::Vector3d torque = J_W * (kr * e_R + kw * (w_ref_W - s.w_W)) + s.w_W.cross(J_W * s.w_W);
  for (int i = 0; i < 3; ++i) {
    d->xfrc_applied[6 * body + i] = force[i];
    d->xfrc_applied[6 * body + 3 + i] = torque[i];
  }
}

}  // namespace

SmoothReference::SmoothReference(const Path& path, const PathFollower::Options& options,
                                 double height_m, double bandwidth_rad_s)
    : path_(path), follower_(path, options), height_m_(height_m), w_(bandwidth_rad_s) {
  p_ = path_.PositionAt(0.0) + Eigen::Vector3d(0.0, 0.0, height_m_);
  v_.setZero();
  a_.setZero();
  const Eigen::Vector3d t = path_.TangentAt(0.0);
  yaw_ = std::atan2(t.y(), t.x());
}

void SmoothReference::Advance(double dt_s) {
  if (dt_s <= 0.0) return;
  follower_.Advance(dt_s);
  const Eigen::Vector3d target = path_.PositionAt(follower_.s()) + Eigen::Vector3d(0, 0, height_m_);
  // Critically damped second-order filter, exact enough at 1 kHz (semi-implicit Euler).
  a_ = w_ * w_ * (target - p_) - 2.0 * w_ * v_;
  v_ += a_ * dt_s;
  p_ += v_ * dt_s;
  const Eigen::Vector3d t = path_.TangentAt(follower_.s());
  if (t.head<2>().norm() > 1e-6) {
    const double target_yaw = std::atan2(t.y(), t.x());
    const double wy = 0.6 * w_;
    const double yaw_acc = wy * wy * WrapAngle(target_yaw - yaw_) - 2.0 * wy * yaw_rate_;
    yaw_rate_ += yaw_acc * dt_s;
    yaw_ = WrapAngle(yaw_ + yaw_rate_ * dt_s);
  }
}

namespace {

// Height of each platform's body origin above the floor at rest, m: the
// single source for the drivers' references, the start pose and the
// physics model's reach.
constexpr double kUgvHeight = 0.15;        // chassis centre on 0.1 m wheels
constexpr double kQuadrotorHeight = 1.5;   // flight altitude
constexpr double kHandheldHeight = 1.3;    // chest height
constexpr double kQuadrupedHeight = 0.365; // trunk origin at 0.30 m leg stance
constexpr double kAtvHeight = 0.53;        // chassis centre on 0.33 m wheels, springs settled

// Rolling vibration of a four-wheeled platform. Each wheel's tread has
// kLugs lugs, and each lug that meets the ground shakes the chassis. The
// rigid bodies on stiff contacts of the physics do not produce this, so the
// IMU's mount is given it: a vertical acceleration, body z, of
//   a = Σ_i (k / 4) v_i sin(N θ_i),
// with θ_i each wheel's angle and v_i = |θ̇_i| r its rim speed. Its
// frequency is N v / (2π r), and it rises with the speed, as does its
// amplitude, as on a real wheeled vehicle. This is what lets a learned
// inertial odometry read a constant speed from the IMU, as the walker's
// cadence and the multirotor's rotor drag do. The four wheels roll in phase
// on a straight. In a steady turn the two sides roll at different speeds
// and their lugs beat (0.8 Hz at 1.5 m/s on a 12 m radius), so the
// amplitude swings. A vehicle at rest, or one turning in place, sees none
// of it: the left and right lugs then cancel. The mount's displacement,
// a / (2π f)², and its velocity swing are fractions of a millimetre and of
// a centimetre per second, with zero mean.
class RollingVibration {
 public:
  static constexpr double kLugs = 8.0;
  // The wheels are the hinge joints wheel_{front,rear}_{left,right}; r in
  // m, k in (m/s²) per m/s of rim speed.
  RollingVibration(const mjModel* m, int base, double wheel_radius_m, double per_speed)
      : base_(base), radius_m_(wheel_radius_m), per_speed_(per_speed) {
    const std::array<const char*, 4> wheels = {"wheel_front_left", "wheel_rear_left", "wheel_front_right",
                                               "wheel_rear_right"};
    for (std::size_t i = 0; i < wheels.size(); ++i) {
      const int joint = mj_name2id(m, mjOBJ_JOINT, wheels[i]);
      if (joint < 0) throw RunError(std::string("platform model has no joint '") + wheels[i] + "'");
      qpos_[i] = m->jnt_qposadr[joint];
      dof_[i] = m->jnt_dofadr[joint];
    }
  }

  // The vibration's specific force, IMU frame, at the state of d.
  Eigen::Vector3d At(const mjData* d, int imu_site) const {
    double a = 0.0;
    for (std::size_t i = 0; i < qpos_.size(); ++i) {
      const double rim_speed = std::abs(d->qvel[dof_[i]]) * radius_m_;
      a += 0.25 * per_speed_ * rim_speed * std::sin(kLugs * d->qpos[qpos_[i]]);
    }
    // Body z in the IMU's frame.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WI(d->site_xmat + 9 * imu_site);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WB(d->xmat + 9 * base_);
    return a * (R_WI.transpose() * R_WB.col(2));
  }

 private:
  int base_;
  double radius_m_, per_speed_;
  std::array<int, 4> qpos_{}, dof_{};
};

// ugv: pure pursuit on a skid-steer base, speed from the reference's
// progress along the route; its IMU mount feels the tread's rolling
// vibration (RollingVibration, k = 0.5: 0.5 m/s² at 1 m/s; 12.7 Hz per
// m/s on its 0.1 m wheels, 45 Hz at the 3.5 m/s limit).
class UgvDriver final : public Driver {
 public:
  UgvDriver(const mjModel* m, int base, const Path& path)
      : base_(base), path_(path), ref_(path, {0.6, 0.5, 0.6}, kUgvHeight, 3.0),
        left_{ActuatorId(m, "wheel_front_left"), ActuatorId(m, "wheel_rear_left")},
        right_{ActuatorId(m, "wheel_front_right"), ActuatorId(m, "wheel_rear_right")},
        vibration_(m, base, kWheelRadius, 0.5) {}

  Eigen::Vector3d MountVibration(const mjData* d, int imu_site) const override {
    return vibration_.At(d, imu_site);
  }

  void Control(const mjModel* m, mjData* d, double /*t_s*/, double dt_s) override {
    ref_.Advance(dt_s);
    const BodyState s = ReadBody(m, d, base_);
    s_robot_ = path_.Project(s.p_W, s_robot_ - 0.5, s_robot_ + 2.0);
    const double s_ref = ref_.follower().s();
    const double v_fwd = s.R_WB.col(0).dot(s.v_W);
    double v_cmd = ref_.follower().speed() + 1.0 * (s_ref - s_robot_);
    v_cmd = std::clamp(v_cmd, 0.0, 3.5);
    const double lookahead = 0.6 + 0.5 * std::abs(v_fwd);
    const Eigen::Vector3d goal = path_.PositionAt(std::min(s_robot_ + lookahead, s_ref + 0.3));
    const Eigen::Vector3d to_goal_B = s.R_WB.transpose() * (goal - s.p_W);
    const double dist = to_goal_B.head<2>().norm();
    double omega = 0.0;
    if (dist > 0.05) {
      const double alpha = std::atan2(to_goal_B.y(), to_goal_B.x());
      if (std::abs(alpha) > kPi / 2.0) {
        v_cmd = 0.0;  // turn in place towards the path
        omega = std::clamp(2.0 * alpha, -1.5, 1.5);
      } else {
        v_cmd *= std::cos(alpha);  // slow down while the heading error is large
        omega = std::clamp(v_cmd * 2.0 * std::sin(alpha) / dist, -1.5, 1.5);  // pure pursuit
      }
    } else {
      v_cmd = 0.0;
    }
    lag_ = s_ref - s_robot_;
    constexpr double kTrack = 0.52;  // m, track width between the wheel centres
    for (int i = 0; i < 2; ++i) {
      d->ctrl[left_[i]] = (v_cmd - 0.5 * omega * kTrack) / kWheelRadius;
      d->ctrl[right_[i]] = (v_cmd + 0.5 * omega * kTrack) / kWheelRadius;
    }
  }

  double TrackingError(const mjModel* m, const mjData* d) const override {
    const BodyState s = ReadBody(m, d, base_);
    const double lateral = (s.p_W - path_.PositionAt(s_robot_)).head<2>().norm();
    // Falling 2.5 m behind the reference (held by a wall, stuck) fails the
    // run as surely as drifting 1.5 m off the path.
    return std::max(lateral, std::abs(lag_) * MaxTrackingError() / 2.5);
  }
  double MaxTrackingError() const override { return 1.5; }

 private:
  int base_;
  const Path& path_;
  SmoothReference ref_;
  static constexpr double kWheelRadius = 0.1;  // m
  std::array<int, 2> left_, right_;
  RollingVibration vibration_;
  double s_robot_ = 0.0;
  double lag_ = 0.0;
};

// atv: pure pursuit with Ackermann steering of the front wheels and all
// four wheels driven at the speed of the reference's progress along the
// route (the driven wheels share one speed; the tyres scrub a little in
// turns, as on a vehicle with locked differentials). Its IMU mount feels
// the tyres' rolling vibration (RollingVibration, k = 0.2: its suspension
// keeps the chassis calmer than the ugv's; 3.9 Hz per m/s on its 0.33 m
// wheels, 58 Hz at 15 m/s).
class AtvDriver final : public Driver {
 public:
  AtvDriver(const mjModel* m, int base, const Path& path)
      : base_(base), path_(path), ref_(path, {2.0, 3.0, 8.0}, kAtvHeight, 3.0),
        steer_{ActuatorId(m, "steer_front_left"), ActuatorId(m, "steer_front_right")},
        wheels_{ActuatorId(m, "wheel_front_left"), ActuatorId(m, "wheel_front_right"),
                ActuatorId(m, "wheel_rear_left"), ActuatorId(m, "wheel_rear_right")},
        vibration_(m, base, kWheelRadius, 0.2) {}

  Eigen::Vector3d MountVibration(const mjData* d, int imu_site) const override {
    return vibration_.At(d, imu_site);
  }

  void Control(const mjModel* m, mjData* d, double /*t_s*/, double dt_s) override {
    constexpr double kWheelbase = 1.5;  // m, front to rear axle
    constexpr double kTrack = 1.3;      // m, between the wheel centres
    ref_.Advance(dt_s);
    const BodyState s = ReadBody(m, d, base_);
    s_robot_ = path_.Project(s.p_W, s_robot_ - 1.0, s_robot_ + 5.0);
    const double s_ref = ref_.follower().s();
    const double v_fwd = s.R_WB.col(0).dot(s.v_W);
    const double v_cmd = std::clamp(ref_.follower().speed() + 0.8 * (s_ref - s_robot_), 0.0, 16.0);
    // Pure pursuit about the rear axle: curvature 2 sin α / l_d.
    const double lookahead = 3.0 + 0.6 * std::abs(v_fwd);
    const Eigen::Vector3d rear = s.p_W - 0.75 * s.R_WB.col(0);
    const Eigen::Vector3d goal = path_.PositionAt(s_robot_ + lookahead);
    const Eigen::Vector3d to_goal_B = s.R_WB.transpose() * (goal - rear);
    const double alpha = std::atan2(to_goal_B.y(), to_goal_B.x());
    const double ld = std::max(to_goal_B.head<2>().norm(), 0.5);
    const double delta = std::clamp(std::atan(2.0 * kWheelbase * std::sin(alpha) / ld), -0.5, 0.5);
    double left = delta, right = delta;
    if (std::abs(delta) > 1e-6) {
      const double R = kWheelbase / std::tan(delta);  // signed turn radius, + to the left
      left = std::atan(kWheelbase / (R - 0.5 * kTrack));
      right = std::atan(kWheelbase / (R + 0.5 * kTrack));
    }
    d->ctrl[steer_[0]] = left;
    d->ctrl[steer_[1]] = right;
    for (int w : wheels_) d->ctrl[w] = v_cmd / kWheelRadius;
    lag_ = s_ref - s_robot_;
  }

  double TrackingError(const mjModel* m, const mjData* d) const override {
    const BodyState s = ReadBody(m, d, base_);
    const double lateral = (s.p_W - path_.PositionAt(s_robot_)).head<2>().norm();
    // Falling 6 m behind the reference fails the run as drifting 3 m off the path.
    return std::max(lateral, std::abs(lag_) * MaxTrackingError() / 6.0);
  }
  double MaxTrackingError() const override { return 3.0; }

 private:
  int base_;
  const Path& path_;
  SmoothReference ref_;
  static constexpr double kWheelRadius = 0.33;  // m
  std::array<int, 2> steer_;
  std::array<int, 4> wheels_;
  RollingVibration vibration_;
  double s_robot_ = 0.0;
  double lag_ = 0.0;
};

// quadrotor: geometric tracking control on SE(3) (Lee, Leok and McClamroch,
// CDC 2010, Eqs. (15)-(19)) with a thrust/moment mixer over the four rotors.
class QuadrotorDriver final : public Driver {
 public:
  QuadrotorDriver(const mjModel* m, int base, const Path& path)
      : base_(base), ref_(path, {1.0, 1.0, 1.0}, kQuadrotorHeight, 2.5) {
    mass_ = m->body_subtreemass[base];
    J_ = BodyInertia(m, base);
    Eigen::Matrix4d A;
    for (int i = 0; i < 4; ++i) {
      const std::string name = "rotor" + std::to_string(i);
      rotor_[i] = ActuatorId(m, name);
      const int site = m->actuator_trnid[2 * rotor_[i]];
      const double x = m->site_pos[3 * site] - m->body_ipos[3 * base];
      const double y = m->site_pos[3 * site + 1] - m->body_ipos[3 * base + 1];
      A(0, i) = 1.0;
      A(1, i) = y;
      A(2, i) = -x;
      A(3, i) = m->actuator_gear[6 * rotor_[i] + 5];
      max_thrust_[i] = m->actuator_ctrlrange[2 * rotor_[i] + 1];
    }
    mixer_ = A.inverse();
  }

  void Control(const mjModel* m, mjData* d, double /*t_s*/, double dt_s) override {
    ref_.Advance(dt_s);
    const BodyState s = ReadBody(m, d, base_);
    constexpr double kp = 6.0, kd = 4.5, kr = 60.0, kw = 14.0;
    const Eigen::Vector3d e_p = s.p_W - ref_.p();
    const Eigen::Vector3d e_v = s.v_W - ref_.v();
    // The reference's rotor drag is fed forward (as Faessler et al. do), so
    // the drag does not become a tracking lag.
    const Eigen::Vector3d F =
        mass_ * (-kp * e_p - kd * e_v + ref_.a() + Eigen::Vector3d(0.0, 0.0, kGravity)) -
        RotorDrag(s.R_WB, ref_.v());
    const Eigen::Vector3d b3 = F.normalized();
    const Eigen::Vector3d b1c(std::cos(ref_.yaw()), std::sin(ref_.yaw()), 0.0);
    const Eigen::Vector3d b2 = b3.cross(b1c).normalized();
    Eigen::Matrix3d R_d;
    R_d << b2.cross(b3), b2, b3;
    const Eigen::Matrix3d& R = s.R_WB;
    const Eigen::Matrix3d E = 0.5 * (R_d.transpose() * R - R.transpose() * R_d);
    const Eigen::Vector3d e_R(E(2, 1), E(0, 2), E(1, 0));
    const Eigen::Vector3d w_B = R.transpose() * s.w_W;
    const Eigen::Vector3d w_d_B = R.transpose() * Eigen::Vector3d(0.0, 0.0, ref_.yaw_rate());
    const Eigen::Vector3d e_w = w_B - w_d_B;
    const Eigen::Vector3d M = J_ * (-kr * e_R - kw * e_w) + w_B.cross(J_ * w_B);
    const double thrust = F.dot(R.col(2));
    const Eigen::Vector4d u = mixer_ * Eigen::Vector4d(thrust, M.x(), M.y(), M.z());
    for (int i = 0; i < 4; ++i) d->ctrl[rotor_[i]] = std::clamp(u[i], 0.0, max_thrust_[i]);
    // The rotors' drag acts on the airframe at its centre of mass.
    const Eigen::Vector3d drag_W = RotorDrag(R, s.v_W);
    for (int i = 0; i < 3; ++i) {
      d->xfrc_applied[6 * base_ + i] = drag_W[i];
      d->xfrc_applied[6 * base_ + 3 + i] = 0.0;
    }
  }

  double TrackingError(const mjModel* /*m*/, const mjData* d) const override {
    return (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * base_) - ref_.p()).norm();
  }
  double MaxTrackingError() const override { return 1.0; }

 private:
  // Rotor drag (Faessler, Franchi and Scaramuzza, "Differential Flatness of
  // Quadrotor Dynamics Subject to Rotor Drag", RA-L 2018): the blades'
  // induced and profile drag, linear in the velocity in the rotor plane,
  // F = −m R D Rᵀ v with D = diag(d_x, d_y, 0). It is why a multirotor's
  // accelerometer feels its airspeed (−d v in the body x-y plane, 0.4 m/s²
  // at 1 m/s): without it steady flight at any speed reads exactly as
  // hover. D = 0.4 s⁻¹ is a magnitude typical of a small multirotor.
  Eigen::Vector3d RotorDrag(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& v_W) const {
    constexpr double kDragX = 0.4, kDragY = 0.4;  // 1/s
    const Eigen::Vector3d v_B = R_WB.transpose() * v_W;
    return -mass_ * (R_WB * Eigen::Vector3d(kDragX * v_B.x(), kDragY * v_B.y(), 0.0));
  }

  int base_;
  SmoothReference ref_;
  double mass_ = 0.0;
  Eigen::Matrix3d J_;
  std::array<int, 4> rotor_{};
  std::array<double, 4> max_thrust_{};
  Eigen::Matrix4d mixer_;
};

// handheld: the rig is carried at chest height by a walking person; the
// hand's wrench follows the route with the motion of a human gait at the
// walking speed v: a vertical bob and a forward surge at the step frequency,
// a lateral sway at the stride frequency (half of it). The cadence rises
// with the speed, about linearly over normal walking, f = 0.9 + 0.7 v steps
// per second (1.6 at 1 m/s, 1.9 at 1.4 m/s, 2.0 at 1.6 m/s), and the bob
// with the step length v / f; this is what lets pedestrian dead reckoning
// and learned inertial odometry read the speed from the IMU.
class HandheldDriver final : public Driver {
 public:
  HandheldDriver(const mjModel* m, int base, const Path& path)
      : base_(base), ref_(path, {0.6, 0.6, 0.8}, kHandheldHeight, 3.0) {
    mass_ = m->body_subtreemass[base];
    J_ = BodyInertia(m, base);
  }

  void Control(const mjModel* m, mjData* d, double /*t_s*/, double dt_s) override {
    ref_.Advance(dt_s);
    constexpr double kBobPerStepLength = 0.035;  // vertical amplitude per metre of step (2.5 cm at 0.7 m)
    constexpr double kSurge = 0.05;              // forward velocity swing, fraction of v
    constexpr double kSwayM = 0.02;              // lateral amplitude, m
    const double speed = ref_.follower().speed();
    const double step_hz = 0.9 + 0.7 * speed;
    const double w = 2.0 * kPi * step_hz;
    phase_ = std::fmod(phase_ + w * dt_s, 4.0 * kPi);  // two steps: one stride
    const double phi = phase_;
    const double bob = kBobPerStepLength * speed / step_hz;
    const double surge = kSurge * speed / w;  // position amplitude of the swing
    const double gait = std::clamp(speed / 0.3, 0.0, 1.0);  // the sway fades out at a standstill
    const double yaw = ref_.yaw();
    const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0);
    const Eigen::Vector3d lateral(-std::sin(yaw), std::cos(yaw), 0.0);
    Eigen::Vector3d p = ref_.p(), v = ref_.v(), a = ref_.a();
    // Bob z = A sin φ, surge x = S sin φ, sway y = B sin(φ / 2), with φ' = w
    // (derivatives analytic, the gait held over a step).
    p.z() += bob * std::sin(phi);
    v.z() += bob * w * std::cos(phi);
    a.z() += -bob * w * w * std::sin(phi);
    p += surge * std::sin(phi) * forward;
    v += surge * w * std::cos(phi) * forward;
    a += -surge * w * w * std::sin(phi) * forward;
    p += gait * kSwayM * std::sin(0.5 * phi) * lateral;
    v += gait * kSwayM * 0.5 * w * std::cos(0.5 * phi) * lateral;
    a += -gait * kSwayM * 0.25 * w * w * std::sin(0.5 * phi) * lateral;
    const double roll = 0.03 * gait * std::sin(0.5 * phi);
    const double pitch = 0.02 * gait * std::sin(phi);
    const Eigen::Matrix3d R_ref = FromRollPitchYaw(roll, pitch, yaw + 0.02 * gait * std::sin(0.5 * phi));
    ApplyGuidingWrench(m, d, base_, mass_, J_, p, v, a, R_ref,
                       Eigen::Vector3d(0.0, 0.0, ref_.yaw_rate()), Eigen::Vector3d::Constant(400.0),
                       Eigen::Vector3d::Constant(40.0), 400.0, 40.0, 1.0);
    target_ = p;
  }

  double TrackingError(const mjModel* /*m*/, const mjData* d) const override {
    return (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * base_) - target_).norm();
  }
  double MaxTrackingError() const override { return 0.5; }

 private:
  int base_;
  SmoothReference ref_;
  double mass_ = 0.0;
  Eigen::Matrix3d J_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double phase_ = 0.0;  // gait phase, rad, over one stride
};

// quadruped: a trot gait on position-servoed legs (planar two-link inverse
// kinematics per leg) plus a guiding wrench on the trunk that supplies 60 %
// of the weight, holds it level and steers it along the route.
class QuadrupedDriver final : public Driver {
 public:
  QuadrupedDriver(const mjModel* m, int base, const Path& path)
      : base_(base), ref_(path, {0.5, 0.5, 0.8}, kQuadrupedHeight, 3.0) {
    mass_ = m->body_subtreemass[base];
    J_ = 1.5 * BodyInertia(m, base);  // trunk plus a share for the legs
    const std::array<const char*, 4> legs = {"fl", "fr", "hl", "hr"};
    for (int i = 0; i < 4; ++i) {
      hip_[i] = ActuatorId(m, std::string(legs[i]) + "_hip");
      knee_[i] = ActuatorId(m, std::string(legs[i]) + "_knee");
    }
  }

  void InitJoints(const mjModel* m, mjData* d) override {
    for (int i = 0; i < 4; ++i) {
      const auto [q1, q2] = Ik(0.0, -kLegHeight);
      const int hip_joint = m->actuator_trnid[2 * hip_[i]];
      const int knee_joint = m->actuator_trnid[2 * knee_[i]];
      d->qpos[m->jnt_qposadr[hip_joint]] = q1;
      d->qpos[m->jnt_qposadr[knee_joint]] = q2;
      d->ctrl[hip_[i]] = q1;
      d->ctrl[knee_[i]] = q2;
    }
  }

  void Control(const mjModel* m, mjData* d, double t_s, double dt_s) override {
    ref_.Advance(dt_s);
    const Eigen::Matrix3d R_ref = RotZ(ref_.yaw());
    ApplyGuidingWrench(m, d, base_, mass_, J_, ref_.p(), ref_.v(), ref_.a(), R_ref,
                       Eigen::Vector3d(0.0, 0.0, ref_.yaw_rate()), Eigen::Vector3d(150, 150, 150),
                       Eigen::Vector3d(25, 25, 25), 600.0, 50.0, 0.6);
    // Trot: diagonal pairs half a cycle apart; stride matches the speed so
    // stance feet stay still on the ground.
    const double v = ref_.follower().speed();
    const bool walking = v > 0.05 || std::abs(ref_.yaw_rate()) > 0.1;
    const double phase = std::fmod(t_s / kCycleS, 1.0);  // gait phase from the clock
    const double stride = v * 0.5 * kCycleS;
    const std::array<double, 4> offset = {0.0, 0.5, 0.5, 0.0};  // fl, fr, hl, hr
    const std::array<double, 4> hip_x = {0.2, 0.2, -0.2, -0.2};  // hip positions along the trunk, m
    // On a slope (stairs) the trunk stays level, so each foot reaches for the
    // ground under its hip: z offset = hip_x · slope; the swing lifts higher.
    const Eigen::Vector3d tangent = ref_.path().TangentAt(ref_.follower().s());
    const double run = tangent.head<2>().norm();
    const double slope = run > 1e-6 ? std::clamp(tangent.z() / run, -1.0, 1.0) : 0.0;
    const double lift = kLift + 0.12 * std::abs(slope);
    for (int i = 0; i < 4; ++i) {
      double x = 0.0, z = -kLegHeight + hip_x[i] * slope;
      if (walking) {
        const double p = std::fmod(phase + offset[i], 1.0);
        if (p < 0.5) {
          x = 0.5 * stride - stride * (p / 0.5);
        } else {
          const double u = (p - 0.5) / 0.5;
          x = -0.5 * stride + stride * u;
          z += lift * std::sin(kPi * u);
        }
      }
      const auto [q1, q2] = Ik(x, z);
      d->ctrl[hip_[i]] = q1;
      d->ctrl[knee_[i]] = q2;
    }
  }

  double TrackingError(const mjModel* /*m*/, const mjData* d) const override {
    return (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * base_) - ref_.p()).norm();
  }
  double MaxTrackingError() const override { return 0.5; }

 private:
  static constexpr double kLegHeight = 0.30;       // hip to foot centre at stance, m
  static constexpr double kLink = 0.2;             // thigh and shank length, m
  static constexpr double kLift = 0.06;            // swing foot clearance, m
  static constexpr double kCycleS = 0.5;           // gait cycle, s

  // Planar two-link inverse kinematics for a foot at (x forward, z up) from
  // the hip, joints about +y: foot = l(-sin q1, -cos q1) + l(-sin(q1+q2), -cos(q1+q2)).
  static std::pair<double, double> Ik(double x, double z) {
    const double d2 = x * x + z * z;
    const double c2 = std::clamp((d2 - 2.0 * kLink * kLink) / (2.0 * kLink * kLink), -1.0, 1.0);
    const double q2 = std::acos(c2);
    const double q1 = std::atan2(-x, -z) - std::atan2(kLink * std::sin(q2), kLink + kLink * std::cos(q2));
    return {q1, q2};
  }

  int base_;
  SmoothReference ref_;
  double mass_ = 0.0;
  Eigen::Matrix3d J_;
  std::array<int, 4> hip_{}, knee_{};
};

[[noreturn]] void UnknownPlatform(const std::string& platform) {
  std::string valid;
  for (const auto& name : PlatformNames()) valid += (valid.empty() ? "" : ", ") + name;
  throw InputError("platform = " + platform + ": unknown platform; valid: " + valid);
}

}  // namespace

double PlatformNominalHeight(const std::string& platform) {
  if (platform == "ugv") return kUgvHeight;
  if (platform == "quadrotor") return kQuadrotorHeight;
  if (platform == "handheld") return kHandheldHeight;
  if (platform == "quadruped") return kQuadrupedHeight;
  if (platform == "atv") return kAtvHeight;
  UnknownPlatform(platform);
}

std::unique_ptr<Driver> CreateDriver(const std::string& platform, const mjModel* m, int base,
                                     const Path& path) {
  if (platform == "ugv") return std::make_unique<UgvDriver>(m, base, path);
  if (platform == "quadrotor") return std::make_unique<QuadrotorDriver>(m, base, path);
  if (platform == "handheld") return std::make_unique<HandheldDriver>(m, base, path);
  if (platform == "quadruped") return std::make_unique<QuadrupedDriver>(m, base, path);
  if (platform == "atv") return std::make_unique<AtvDriver>(m, base, path);
  UnknownPlatform(platform);
}

}  // namespace gauntlet::sim
