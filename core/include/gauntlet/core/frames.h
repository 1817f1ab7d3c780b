// Frames and SE(3)/SO(3) helpers. Monogram notation throughout:
//   X_AB     pose of frame B in frame A (maps B coordinates to A coordinates)
//   p_AB_C   position of B relative to A, expressed in C
//   w_AB_C   angular velocity of B relative to A, expressed in C
//   v_AB_C   linear velocity of B relative to A, expressed in C
// Frames: W world (z up, gravity -z), B platform body (x forward, y left,
// z up), I the IMU, S a sensor.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gauntlet {

using Pose = Eigen::Isometry3d;

// Standard gravity, m/s².
inline constexpr double kGravity = 9.80665;

// Gravity vector in the world frame, m/s².
inline Eigen::Vector3d GravityW() { return {0.0, 0.0, -kGravity}; }

// Skew-symmetric matrix [v]× such that [v]× u = v × u.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// SO(3) exponential map of a rotation vector (rad).
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& phi);

// SO(3) logarithm: the rotation vector (rad) of a rotation matrix.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

// Right Jacobian of SO(3), Forster et al. (2017) Eq. (8).
Eigen::Matrix3d RightJacobianSO3(const Eigen::Vector3d& phi);

// Builds a pose from a rotation and a translation.
Pose MakePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p);

// Builds a pose from a unit quaternion and a translation.
Pose MakePose(const Eigen::Quaterniond& q, const Eigen::Vector3d& p);

// Rotation about world z by yaw (rad).
Eigen::Matrix3d RotZ(double yaw_rad);

// The pose a fraction u in [0, 1] of the way from a to b: translation
// interpolated linearly, rotation along the geodesic (quaternion slerp).
// Sensors use it for poses between physics steps.
Pose Interpolate(const Pose& a, const Pose& b, double u);

// Roll-pitch-yaw (ZYX intrinsic) of a rotation, rad.
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R);

// Rotation from roll, pitch, yaw (rad), R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d FromRollPitchYaw(double roll, double pitch, double yaw);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

}  // namespace gauntlet
