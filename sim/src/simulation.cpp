#include "gauntlet/sim/simulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <mujoco/mujoco.h>

#include "drivers.h"
#include "gauntlet/core/error.h"
#include "gauntlet/core/log.h"
#include "gauntlet/sim/mjcf_model.h"
#include "gauntlet/sim/world_info.h"

namespace gauntlet::sim {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Inner text of the single top-level <tag>...</tag> section of an MJCF file
// ("" when absent). The bundled assets keep each section once.
std::string Section(const std::string& xml, const std::string& tag, const std::string& file) {
  const std::string open = "<" + tag;
  std::size_t start = std::string::npos;
  for (std::size_t pos = xml.find(open); pos != std::string::npos; pos = xml.find(open, pos + 1)) {
    const char next = xml[pos + open.size()];
    if (next == '>' || next == ' ' || next == '\n') {
      start = pos;
      break;
    }
  }
  if (start == std::string::npos) return "";
  const std::size_t body = xml.find('>', start);
  if (xml[body - 1] == '/') return "";
  const std::string close = "</" + tag + ">";
  const std::size_t end = xml.rfind(close);
  if (end == std::string::npos || end < body) {
    throw InputError(file + ": <" + tag + "> is not closed");
  }
  return xml.substr(body + 1, end - body - 1);
}

// A time as "12.345 s" from integer nanoseconds.
std::string TimeText(Timestamp t) {
  std::ostringstream ss;
  ss << std::fixed << std::setprecision(3) << ToSeconds(t) << " s";
  return ss.str();
}

std::string WarningText(int warning) {
  switch (warning) {
    case mjWARN_INERTIA: return "mass matrix not positive definite (bad inertia)";
    case mjWARN_CONTACTFULL: return "too many contacts: contact buffer full";
    case mjWARN_CNSTRFULL: return "too many constraints: constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos: physics became unstable";
    case mjWARN_BADQVEL: return "bad qvel: physics became unstable";
    case mjWARN_BADQACC: return "bad qacc: physics became unstable";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "warning " + std::to_string(warning);
  }
}

// Distance from p to a polyline (a point when it has one vertex), m.
double DistanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& line) {
  double best = (p - line.front()).norm();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector3d d = line[i] - line[i - 1];
    const double dd = d.squaredNorm();
    const double u = dd > 0.0 ? std::clamp((p - line[i - 1]).dot(d) / dd, 0.0, 1.0) : 0.0;
    best = std::min(best, (line[i - 1] + u * d - p).norm());
  }
  return best;
}

// The MJCF text without the self-closing <geom name="..."/> elements named.
std::string DropGeoms(std::string xml, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    const std::size_t start = xml.find("<geom name=\"" + name + "\"");
    if (start == std::string::npos) continue;
    const std::size_t end = xml.find('>', start);
    if (end == std::string::npos || xml[end - 1] != '/') continue;  // not self-closing: keep
    xml.erase(start, end + 1 - start);
  }
  return xml;
}

// Throws InputError naming the file and tag when an MJCF file has a
// top-level section the composer does not carry over.
void CheckSections(const std::string& xml, const std::string& file,
                   const std::vector<std::string>& allowed) {
  const std::size_t root = xml.find("<mujoco");
  if (root == std::string::npos) throw InputError(file + ": no <mujoco> element");
  int depth = 0;
  for (std::size_t pos = xml.find('>', root) + 1; pos < xml.size();) {
    const std::size_t lt = xml.find('<', pos);
    if (lt == std::string::npos) break;
    if (xml.compare(lt, 4, "<!--") == 0) {
      const std::size_t end = xml.find("-->", lt);
      pos = end == std::string::npos ? xml.size() : end + 3;
      continue;
    }
    const std::size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) throw InputError(file + ": unterminated tag");
    const bool closing = xml[lt + 1] == '/';
    const bool self_closing = xml[gt - 1] == '/';
    if (closing) {
      --depth;
    } else {
      if (depth == 0) {
        const std::size_t name_end = xml.find_first_of(" \t\n/>", lt + 1);
        const std::string tag = xml.substr(lt + 1, name_end - lt - 1);
        if (std::find(allowed.begin(), allowed.end(), tag) == allowed.end()) {
          std::string valid;
          for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
          throw InputError(file + ": <" + tag + ">: section not supported here; valid: " + valid);
        }
      }
      if (!self_closing) ++depth;
    }
    pos = gt + 1;
    if (depth < 0) break;  // </mujoco>
  }
}

// "world 'office' with platform 'ugv'", for load errors.
std::string WorldText(const SimulationConfig& config) {
  return "world '" + config.world + "' with platform '" + config.platform + "'";
}

std::string Num(double x) {
  std::ostringstream ss;
  ss.precision(17);
  ss << x;
  return ss.str();
}

// Time the platform settles at its start pose before t = 0, s.
constexpr double kSettleS = 1.0;

// Static geoms farther than this from the route are left out of the physics
// model, m: the tracking limits (1.5 m off, 2.5 m behind along the route)
// plus the platform's own extent (< 0.7 m) and a margin.
constexpr double kReachM = 5.0;

}  // namespace

struct Simulation::Impl {
  SimulationConfig config;
  std::string mjcf;
  MjModelPtr model;
  MjDataPtr data;
  std::unique_ptr<Path> path;
  std::unique_ptr<Driver> driver;
  int base = -1;
  int imu_site = -1;
  int gyro_adr = -1;
  int accel_adr = -1;
  Timestamp step_ns = 0;
  std::int64_t steps = 0;
  Eigen::Vector3d bounds_min_W, bounds_max_W;
};

Simulation::Simulation(const SimulationConfig& config) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.config = config;
  const double step_ns = 1e9 / config.physics_rate_hz;
  if (!(config.physics_rate_hz > 0.0) || std::abs(step_ns - std::round(step_ns)) > 1e-6) {
    throw InputError("physics_rate_hz = " + Num(config.physics_rate_hz) +
                     ": 1e9 / rate must be a whole number of nanoseconds");
  }
  s.step_ns = static_cast<Timestamp>(std::llround(step_ns));
  if (config.route.empty()) throw InputError("route: must have at least one point");

  const WorldInfo world = LoadWorldInfo(config.world);
  const std::string platform_file =
      SourceRoot() + "/assets/platforms/" + config.platform + ".xml";
  PlatformNominalHeight(config.platform);  // validates the name
  const std::string world_xml = ReadFile(world.mjcf_path);
  const std::string platform_xml = ReadFile(platform_file);
  CheckSections(world_xml, world.mjcf_path, {"asset", "worldbody"});
  CheckSections(platform_xml, platform_file, {"default", "asset", "worldbody", "actuator", "sensor"});

  // Compose: harness sections, the world placed by X_WA, then the platform.
  const Eigen::Quaterniond q_WA(config.X_WA.linear());
  const Eigen::Vector3d p_WA = config.X_WA.translation();
  const auto compose = [&](const std::string& world_body) {
    std::ostringstream xml;
    xml << "<mujoco model=\"gauntlet_" << config.world << "_" << config.platform << "\">\n"
        << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
        << "  <option timestep=\"" << Num(1.0 / config.physics_rate_hz)
        << "\" gravity=\"0 0 " << Num(-kGravity) << "\" integrator=\"Euler\"/>\n"
        << "  <size njmax=\"1000\" nconmax=\"300\"/>\n"
        << "  <default>" << Section(platform_xml, "default", platform_file) << "</default>\n"
        << "  <asset>" << Section(world_xml, "asset", world.mjcf_path)
        << Section(platform_xml, "asset", platform_file) << "</asset>\n"
        << "  <worldbody>\n    <body name=\"world_placement\" pos=\"" << Num(p_WA.x()) << " "
        << Num(p_WA.y()) << " " << Num(p_WA.z()) << "\" quat=\"" << Num(q_WA.w()) << " "
        << Num(q_WA.x()) << " " << Num(q_WA.y()) << " " << Num(q_WA.z()) << "\">" << world_body
        << "</body>\n"
        << Section(platform_xml, "worldbody", platform_file) << "  </worldbody>\n"
        << "  <actuator>" << Section(platform_xml, "actuator", platform_file) << "</actuator>\n"
        << "  <sensor>" << Section(platform_xml, "sensor", platform_file) << "</sensor>\n"
        << "</mujoco>\n";
    return xml.str();
  };
  const std::string world_body = Section(world_xml, "worldbody", world.mjcf_path);
  s.mjcf = compose(world_body);

  // The physics model holds only the static geoms the platform can reach:
  // MuJoCo 2.2.2 updates and pair-tests every geom every step, so a large
  // world would cost physics time for walls far from the route. A geom is
  // kept when its bounding sphere comes within kReachM of the route (raised
  // to the platform's height); the run fails long before the platform could
  // stray that far (tracking limits 1.5 m off and 2.5 m behind), so it meets
  // the same surfaces as in the full world (the solver's contact order may
  // differ, so trajectories agree physically, not bit for bit). Sensors use
  // the full model (mjcf()).
  std::string physics_xml = s.mjcf;
  {
    const MjModelPtr full = LoadMjcf(s.mjcf, WorldText(config));
    const MjDataPtr full_data = MakeData(full.get());
    mj_kinematics(full.get(), full_data.get());
    const double height = PlatformNominalHeight(config.platform);
    std::vector<Eigen::Vector3d> polyline;
    for (const auto& p : config.route) polyline.push_back(p.p_W + Eigen::Vector3d(0.0, 0.0, height));
    if (config.route_closed && polyline.size() > 1) polyline.push_back(polyline.front());
    std::vector<std::string> far;
    for (int g = 0; g < full->ngeom; ++g) {
      if (full->body_weldid[full->geom_bodyid[g]] != 0) continue;  // platform geoms move
      const char* name = mj_id2name(full.get(), mjOBJ_GEOM, g);
      if (name == nullptr) continue;
      const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(full_data->geom_xpos + 3 * g);
      if (DistanceToPolyline(c, polyline) - full->geom_rbound[g] > kReachM) far.push_back(name);
    }
    physics_xml = compose(DropGeoms(world_body, far));
    log::Debug("physics model of world '" + config.world + "': " + std::to_string(far.size()) + " of " +
               std::to_string(full->ngeom) + " geoms out of the platform's reach left out");
  }
  s.model = LoadMjcf(physics_xml, WorldText(config));
  s.data = MakeData(s.model.get());
  mjModel* m = s.model.get();
  mjData* d = s.data.get();

  s.base = mj_name2id(m, mjOBJ_BODY, "base");
  s.imu_site = mj_name2id(m, mjOBJ_SITE, "imu");
  const int gyro = mj_name2id(m, mjOBJ_SENSOR, "imu_gyro");
  const int accel = mj_name2id(m, mjOBJ_SENSOR, "imu_accel");
  if (s.base < 0 || s.imu_site < 0 || gyro < 0 || accel < 0) {
    throw RunError(platform_file + ": a platform needs a body 'base', a site 'imu' and sensors "
                   "'imu_gyro' and 'imu_accel'");
  }
  s.gyro_adr = m->sensor_adr[gyro];
  s.accel_adr = m->sensor_adr[accel];
  if (config.imu_position_B) {
    for (int i = 0; i < 3; ++i) m->site_pos[3 * s.imu_site + i] = (*config.imu_position_B)[i];
    // A site compiled at its body's origin is flagged as sharing the body's
    // frame and its site_pos is then ignored: clear the flag.
    m->site_sameframe[s.imu_site] = 0;
  }

  // World bounds in W: the box's corners moved by the placement.
  s.bounds_min_W.setConstant(1e300);
  s.bounds_max_W.setConstant(-1e300);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? world.bounds_max.x() : world.bounds_min.x(),
                                 (c & 2) ? world.bounds_max.y() : world.bounds_min.y(),
                                 (c & 4) ? world.bounds_max.z() : world.bounds_min.z());
    const Eigen::Vector3d w = config.X_WA * corner;
    s.bounds_min_W = s.bounds_min_W.cwiseMin(w);
    s.bounds_max_W = s.bounds_max_W.cwiseMax(w);
  }

  s.path = std::make_unique<Path>(config.route, config.route_closed);
  s.driver = CreateDriver(config.platform, m, s.base, *s.path);

  // Start at rest at the route's start, facing along the first segment.
  const int qadr = m->jnt_qposadr[m->body_jntadr[s.base]];
  const Eigen::Vector3d start = s.path->PositionAt(0.0);
  const Eigen::Vector3d tangent = s.path->TangentAt(0.0);
  const double yaw = std::atan2(tangent.y(), tangent.x());
  d->qpos[qadr + 0] = start.x();
  d->qpos[qadr + 1] = start.y();
  d->qpos[qadr + 2] = start.z() + PlatformNominalHeight(config.platform);
  d->qpos[qadr + 3] = std::cos(0.5 * yaw);
  d->qpos[qadr + 4] = 0.0;
  d->qpos[qadr + 5] = 0.0;
  d->qpos[qadr + 6] = std::sin(0.5 * yaw);
  s.driver->InitJoints(m, d);
  // Settle on the ground (contacts loaded, legs in stance, rotors at hover)
  // before the clock starts, so the run begins at rest.
  const int settle_steps = static_cast<int>(std::llround(kSettleS * config.physics_rate_hz));
  for (int i = 0; i < settle_steps; ++i) {
    mj_step1(m, d);
    s.driver->Control(m, d, 0.0, 0.0);
    mj_step2(m, d);
  }
  d->time = 0.0;
  mj_forward(m, d);

}

Simulation::~Simulation() = default;

SimSample Simulation::Step() {
  Impl& s = *impl_;
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  const Timestamp t = s.steps * s.step_ns;
  const double t_s = ToSeconds(t);

  // Positions and velocities at t, then the control for [t, t + dt).
  mj_step1(m, d);
  s.driver->Control(m, d, t_s, ToSeconds(s.step_ns));

  SimSample out;
  out.truth.t = t;
  const Eigen::Vector3d p(d->xpos[3 * s.base], d->xpos[3 * s.base + 1], d->xpos[3 * s.base + 2]);
  const mjtNum* q = d->xquat + 4 * s.base;
  out.truth.X_WB = MakePose(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), p);
  // mjOBJ_XBODY: the body frame (mjOBJ_BODY would be the inertial frame).
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_XBODY, s.base, vel, 0);
  out.truth.v_WB_W = {vel[3], vel[4], vel[5]};
  mj_objectVelocity(m, d, mjOBJ_XBODY, s.base, vel, 1);
  out.truth.w_WB_B = {vel[0], vel[1], vel[2]};

  // Accelerations, constraint forces and acceleration sensors at t; then
  // MuJoCo integrates to t + dt.
  mj_step2(m, d);
  out.w_WI_I = {d->sensordata[s.gyro_adr], d->sensordata[s.gyro_adr + 1], d->sensordata[s.gyro_adr + 2]};
  out.f_I = {d->sensordata[s.accel_adr], d->sensordata[s.accel_adr + 1], d->sensordata[s.accel_adr + 2]};
  out.f_mount_I = s.driver->MountVibration(d, s.imu_site);
  ++s.steps;

  // The run stops when the platform can no longer do what the scenario asks.
  // Any MuJoCo warning invalidates the physics: unstable states, and full
  // contact or constraint buffers (contacts silently dropped).
  for (int w = 0; w < mjNWARNING; ++w) {
    if (d->warning[w].number > 0) {
      throw RunError("MuJoCo warning at t = " + TimeText(t) + ": " + WarningText(w) +
                     " (info " + std::to_string(d->warning[w].lastinfo) + ")");
    }
  }
  const double up = out.truth.X_WB.linear()(2, 2);
  if (up < 0.3) {
    throw RunError("the " + s.config.platform + " flipped at t = " + TimeText(t) +
                   " (body z axis at " + Num(std::acos(std::clamp(up, -1.0, 1.0)) * 180.0 / 3.14159265358979) +
                   " deg from vertical)");
  }
  if ((p.array() < s.bounds_min_W.array()).any() || (p.array() > s.bounds_max_W.array()).any()) {
    throw RunError("the " + s.config.platform + " left the bounds of world '" + s.config.world +
                   "' at t = " + TimeText(t) + ", position (" + Num(p.x()) + ", " + Num(p.y()) +
                   ", " + Num(p.z()) + ")");
  }
  const double err = s.driver->TrackingError(m, d);
  if (err > s.driver->MaxTrackingError()) {
    throw RunError("the " + s.config.platform + " cannot track the route: " + Num(err) +
                   " m from its reference at t = " + TimeText(t) + " (limit " +
                   Num(s.driver->MaxTrackingError()) + " m)");
  }
  return out;
}

Timestamp Simulation::time() const { return impl_->steps * impl_->step_ns; }
Timestamp Simulation::step_ns() const { return impl_->step_ns; }

Pose Simulation::MountInBody(const std::string& site) const {
  const mjModel* m = impl_->model.get();
  const int id = mj_name2id(m, mjOBJ_SITE, site.c_str());
  if (id < 0 || m->site_bodyid[id] != impl_->base) {
    throw InputError("mount = " + site + ": the " + impl_->config.platform + " has no such mount site");
  }
  const mjtNum* q = m->site_quat + 4 * id;
  return MakePose(Eigen::Quaterniond(q[0], q[1], q[2], q[3]),
                  Eigen::Vector3d(m->site_pos[3 * id], m->site_pos[3 * id + 1], m->site_pos[3 * id + 2]));
}

Pose Simulation::X_BI() const { return MountInBody("imu"); }

int Simulation::FindBody(const std::string& name) const {
  return mj_name2id(impl_->model.get(), mjOBJ_BODY, name.c_str());
}

Pose Simulation::BodyPose(int id) const {
  const mjData* d = impl_->data.get();
  if (id < 0 || id >= impl_->model->nbody) throw RunError("BodyPose: no body " + std::to_string(id));
  const mjtNum* q = d->xquat + 4 * id;
  return MakePose(Eigen::Quaterniond(q[0], q[1], q[2], q[3]),
                  Eigen::Vector3d(d->xpos[3 * id], d->xpos[3 * id + 1], d->xpos[3 * id + 2]));
}

const std::string& Simulation::mjcf() const { return impl_->mjcf; }

int Simulation::physics_geom_count() const { return impl_->model->ngeom; }

}  // namespace gauntlet::sim
