#include "rendezvous/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "rendezvous/error.hpp"
#include "rendezvous/sensing/bearing_noise.hpp"
#include "mujoco_state.hpp"

namespace rendezvous {

using namespace mujoco_detail;  // src/mujoco/mujoco_state.hpp

namespace {

/// mju_error inside MuJoCo: the library's default prints and exits the process. The
/// plant turns it into an exception (caught at the plant's boundary), and keeps
/// MuJoCo's warnings off stdout (a failed step is read from mjData::warning).
struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
void throw_mujoco_error(const char* msg) { throw MujocoError(msg); }
void ignore_mujoco_warning(const char*) {}
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = ignore_mujoco_warning;
  });
}

/// MuJoCo's multi-line messages as one line.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::string out;
  for (char c : text)
    if (!(c == ' ' && !out.empty() && out.back() == ' ')) out += c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw InvalidArgument(file + ": " + what);
}

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot read the MJCF model file (missing or unreadable)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// mj_loadXML of `file`, or of `text` under the name `file` through a virtual file.
ModelPtr load(const std::string& file, const std::string* text) {
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    if (text) {
      auto vfs = std::make_unique<mjVFS>();
      mj_defaultVFS(vfs.get());
      const char* name = "rendezvous_team.xml";
      if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(text->size())) != 0)
        fail(file, "MuJoCo could not hold the generated team model");
      const int k = mj_findFileVFS(vfs.get(), name);
      std::memcpy(vfs->filedata[k], text->data(), text->size());
      m = mj_loadXML(name, vfs.get(), error, sizeof error);
      mj_deleteVFS(vfs.get());
    } else {
      m = mj_loadXML(file.c_str(), nullptr, error, sizeof error);
    }
  } catch (const MujocoError& e) {
    fail(file, std::string("MuJoCo: ") + one_line(e.what()));
  }
  if (!m) fail(file, "MuJoCo cannot load it: " + one_line(error));
  return ModelPtr(m);
}

/// The first "<tag ...>" at or after `from` whose name attribute is `name`.
std::size_t find_named(const std::string& xml, const std::string& tag, const std::string& name) {
  const std::regex open("<" + tag + "\\b[^>]*\\bname\\s*=\\s*\"" + name + "\"");
  std::smatch m;
  if (!std::regex_search(xml, m, open)) return std::string::npos;
  return static_cast<std::size_t>(m.position(0));
}

/// The end (one past '>') of the element of `tag` that opens at `start`, counting nested
/// elements of the same tag.
std::size_t element_end(const std::string& xml, std::size_t start, const std::string& tag) {
  int depth = 0;
  std::size_t pos = start;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  while (pos < xml.size()) {
    const std::size_t o = xml.find(open, pos), c = xml.find(close, pos);
    if (c == std::string::npos) return std::string::npos;
    if (o != std::string::npos && o < c) {
      const std::size_t gt = xml.find('>', o);
      if (gt == std::string::npos) return std::string::npos;
      const char after = xml[o + open.size()];
      if (after == ' ' || after == '>' || after == '\n' || after == '\t' || after == '\r') {
        if (xml[gt - 1] != '/') ++depth;  // <body .../> opens nothing
      }
      pos = gt + 1;
    } else {
      --depth;
      pos = c + close.size();
      if (depth == 0) return pos;
    }
  }
  return std::string::npos;
}

/// The copy of robot k: every name and every joint reference gets the suffix _k.
std::string renamed(const std::string& xml, int k) {
  static const std::regex attr(
      "\\b(name|joint|jointinparent|body1|body2|site|geom1|geom2)"
      "(\\s*=\\s*\")([^\"]*)\"");
  return std::regex_replace(xml, attr, "$1$2$3_" + std::to_string(k) + "\"");
}

/// The team world: the robot body and the actuator block, once per robot.
std::string team_xml(const std::string& file, std::string xml, int n) {
  xml = std::regex_replace(xml, std::regex("<!--[\\s\\S]*?-->"), "");
  const std::size_t b0 = find_named(xml, "body", "burger");
  if (b0 == std::string::npos) fail(file, "no <body name=\"burger\"> (the robot the plant copies)");
  const std::size_t b1 = element_end(xml, b0, "body");
  if (b1 == std::string::npos) fail(file, "the body \"burger\" is not closed");
  const std::string body = xml.substr(b0, b1 - b0);
  std::string bodies;
  for (int k = 0; k < n; ++k) bodies += renamed(body, k) + "\n";
  xml.replace(b0, b1 - b0, bodies);
  const std::size_t a0 = xml.find("<actuator>");
  const std::size_t a1 = xml.find("</actuator>");
  if (a0 == std::string::npos || a1 == std::string::npos || a1 < a0)
    fail(file, "no <actuator> block (the wheels' velocity servos)");
  const std::size_t inner0 = a0 + std::string("<actuator>").size();
  const std::string actuators = xml.substr(inner0, a1 - inner0);
  std::string all;
  for (int k = 0; k < n; ++k) all += renamed(actuators, k);
  xml.replace(inner0, a1 - inner0, all);
  for (const char* section : {"<tendon", "<equality", "<sensor", "<contact"})
    if (xml.find(section) != std::string::npos)
      fail(file, std::string("a team cannot copy a ") + (section + 1) +
                     " section (the plant copies the robot body and its actuators only)");
  return xml;
}

/// Finds robot `suffix`'s ids; the suffix is "" in the single-robot model. Throws with
/// one line naming what is missing.
RobotIds robot_ids(const mjModel* m, const std::string& file, const std::string& suffix) {
  RobotIds r;
  r.body = mj_name2id(m, mjOBJ_BODY, ("burger" + suffix).c_str());
  if (r.body < 0) fail(file, "no body \"burger\" (the robot the plant drives)");
  const int root = m->body_jntadr[r.body];
  if (root < 0 || m->jnt_type[root] != mjJNT_FREE || m->body_parentid[r.body] != 0)
    fail(file, "body \"burger\" must be a child of the world with a free joint as its first joint");
  r.qpos = m->jnt_qposadr[root];
  r.qvel = m->jnt_dofadr[root];
  r.z0 = m->qpos0[r.qpos + 2];
  const char* wheels[2] = {"left_wheel", "right_wheel"};
  for (int w = 0; w < 2; ++w) {
    const int j = mj_name2id(m, mjOBJ_JOINT, (wheels[w] + suffix).c_str());
    if (j < 0)
      fail(file, std::string("no joint \"") + wheels[w] +
                     "\" (the plant drives hinge joints left_wheel and right_wheel)");
    if (m->jnt_type[j] != mjJNT_HINGE)
      fail(file, std::string("joint \"") + wheels[w] + "\" must be a hinge");
    if (m->body_rootid[m->jnt_bodyid[j]] != r.body)
      fail(file, std::string("joint \"") + wheels[w] + "\" is not part of body \"burger\"");
    r.wheel_dof[w] = m->jnt_dofadr[j];
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) r.actuator[w] = a;
    if (r.actuator[w] < 0)
      fail(file, std::string("no actuator on joint \"") + wheels[w] + "\" (a velocity servo)");
    const int wb = m->jnt_bodyid[j];
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] == wb && (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0))
        r.tyres[w].push_back(g);
    if (r.tyres[w].empty())
      fail(file, std::string("the body of joint \"") + wheels[w] + "\" has no colliding geom (a tyre)");
  }
  return r;
}

constexpr std::uint64_t kGainStream = 0x6d6a676169ULL;    // "mjgai"
constexpr std::uint64_t kBiasStream = 0x6d6a626961ULL;    // "mjbia"
constexpr std::uint64_t kRadiusStream = 0x6d6a726164ULL;  // "mjrad"

Eigen::Vector2d drawn(const Eigen::Vector2d& mean, double std, std::uint64_t seed, std::uint64_t stream,
                      int robot) {
  NoiseStream s(derive_seed(seed, stream, static_cast<std::uint64_t>(robot)));
  const double a = s.normal(), b = s.normal();
  return mean + std * Eigen::Vector2d(a, b);
}

}  // namespace

void MujocoPlantSettings::validate(int num_robots) const {
  drive.validate();
  require(std::isfinite(timestep) && timestep > 0.0, "timestep must be finite and > 0, got ", timestep);
  require(motor_gain.allFinite(), "motor_gain must be finite");
  require(motor_bias.allFinite(), "motor_bias must be finite");
  require(wheel_radius_scale.allFinite() && (wheel_radius_scale.array() > 0.0).all(),
          "wheel_radius_scale must be finite and > 0, got [", wheel_radius_scale[0], ", ",
          wheel_radius_scale[1], "]");
  for (const auto& [name, v] : {std::pair<const char*, double>{"motor_gain_std", motor_gain_std},
                                {"motor_bias_std", motor_bias_std},
                                {"wheel_radius_std", wheel_radius_std}})
    require(std::isfinite(v) && v >= 0.0, name, " must be finite and >= 0, got ", v);
  require(std::isfinite(floor_friction) && floor_friction > 0.0,
          "floor_friction must be finite and > 0, got ", floor_friction);
  for (std::size_t k = 0; k < payload.size(); ++k) {
    const PayloadChange& p = payload[k];
    require(std::isfinite(p.time) && p.time >= 0.0, "payload[", k, "].time must be >= 0, got ", p.time);
    require(p.robot >= 0 && p.robot < num_robots, "payload[", k, "].robot must be in [0, ", num_robots,
            "), got ", p.robot);
    require(std::isfinite(p.mass), "payload[", k, "].mass must be finite");
    require(k == 0 || payload[k - 1].time <= p.time, "payload[", k,
            "].time: changes must be sorted by time");
  }
}

std::string MujocoPlant::default_model_file() {
  const std::filesystem::path installed =
      std::filesystem::path(RENDEZVOUS_MUJOCO_INSTALLED_DIR) / "turtlebot3_burger.xml";
  if (std::filesystem::exists(installed)) return installed.string();
  return (std::filesystem::path(RENDEZVOUS_MUJOCO_SOURCE_DIR) / "turtlebot3_burger.xml").string();
}

MujocoPlant::MujocoPlant(const MujocoPlantSettings& settings, int num_robots)
    : settings_(settings), num_robots_(num_robots), impl_(std::make_unique<Impl>()) {
  install_handlers();
  require(num_robots > 0, "MujocoPlant: expected at least one robot, got ", num_robots);
  settings_.validate(num_robots);
  const std::string& file = settings_.model_file;
  const std::string text = read_text(file);
  // The single robot first: its errors name the robot file as the user wrote it.
  const ModelPtr single = load(file, nullptr);
  robot_ids(single.get(), file, "");
  const std::string team = team_xml(file, text, num_robots);
  impl_->model = load(file, &team);
  mjModel* m = impl_->model.get();
  m->opt.timestep = settings_.timestep;
  for (int i = 0; i < num_robots; ++i) {
    impl_->robots.push_back(robot_ids(m, file, "_" + std::to_string(i)));
    WheelImpairments w;
    w.gain = drawn(settings_.motor_gain, settings_.motor_gain_std, settings_.seed, kGainStream, i);
    w.bias = drawn(settings_.motor_bias, settings_.motor_bias_std, settings_.seed, kBiasStream, i);
    w.radius_scale = drawn(settings_.wheel_radius_scale, settings_.wheel_radius_std, settings_.seed,
                           kRadiusStream, i);
    require((w.radius_scale.array() > 0.0).all(), "wheel_radius_std: robot ", i,
            " drew a wheel radius scale <= 0; use a smaller spread");
    impairments_.push_back(w);
    // Worn wheels: the tyre geoms' radius (size[0] of a sphere or cylinder).
    for (int s = 0; s < 2; ++s)
      for (int g : impl_->robots[i].tyres[s]) m->geom_size[3 * g] *= w.radius_scale[s];
  }
  // The floor: every geom of the world body.
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == 0) m->geom_friction[3 * g] *= settings_.floor_friction;
  std::vector<double> mass(num_robots);
  for (int i = 0; i < num_robots; ++i) mass[i] = m->body_mass[impl_->robots[i].body];
  for (std::size_t k = 0; k < settings_.payload.size(); ++k) {
    const PayloadChange& p = settings_.payload[k];
    mass[p.robot] += p.mass;
    require(mass[p.robot] > 0.0, "payload[", k, "]: robot ", p.robot, "'s chassis mass would become ",
            mass[p.robot], " kg (<= 0)");
  }
}

MujocoPlant::~MujocoPlant() = default;

Eigen::Vector2d MujocoPlant::wheel_set_points(int i, const Eigen::Vector2d& eta) const {
  const WheelImpairments& w = impairments_[i];
  return w.gain.cwiseProduct(settings_.drive.wheel_speeds(eta)) + w.bias;
}

std::unique_ptr<PlantState> MujocoPlant::do_make_state(std::span<const UnicycleState> initial) const {
  auto s = std::make_unique<MujocoState>();
  s->model.reset(mj_copyModel(nullptr, impl_->model.get()));
  s->data.reset(mj_makeData(s->model.get()));
  for (int i = 0; i < num_robots_; ++i) do_place(*s, i, initial[i]);
  return s;
}

void MujocoPlant::do_place(PlantState& state, int i, const UnicycleState& x) const {
  MujocoState& s = as_state(state);
  const RobotIds& r = impl_->robots[i];
  mjtNum* qpos = s.data->qpos + r.qpos;
  mjtNum* qvel = s.data->qvel + r.qvel;
  const double phi = x[2];
  qpos[0] = x[0];
  qpos[1] = x[1];
  qpos[2] = r.z0;
  qpos[3] = std::cos(0.5 * phi);  // yaw quaternion (w, 0, 0, z)
  qpos[4] = 0.0;
  qpos[5] = 0.0;
  qpos[6] = std::sin(0.5 * phi);
  qvel[0] = x[3] * std::cos(phi);  // free joint: linear velocity in the world frame,
  qvel[1] = x[3] * std::sin(phi);  // angular velocity in the body frame
  qvel[2] = 0.0;
  qvel[3] = 0.0;
  qvel[4] = 0.0;
  qvel[5] = x[4];
  const Eigen::Vector2d w = settings_.drive.wheel_speeds(x.tail<2>());
  for (int k = 0; k < 2; ++k) s.data->qvel[r.wheel_dof[k]] = w[k];
  mj_forward(s.model.get(), s.data.get());
}

void MujocoPlant::do_step(PlantState& state, double t, double dt,
                          std::span<const Eigen::Vector2d> commands) const {
  MujocoState& s = as_state(state);
  if (s.failed) return;
  mjModel* m = s.model.get();
  mjData* d = s.data.get();
  // Payload changes due by the end of this step start with it.
  bool mass_changed = false;
  while (s.next_payload < settings_.payload.size() &&
         settings_.payload[s.next_payload].time < t + 0.5 * dt) {
    const PayloadChange& p = settings_.payload[s.next_payload++];
    m->body_mass[impl_->robots[p.robot].body] += p.mass;
    mass_changed = true;
  }
  try {
    // The derived constants (subtree masses, inverse weights) follow the new mass;
    // mj_setConst works on a scratch mjData, since it poses the model at qpos0.
    if (mass_changed) mj_setConst(m, DataPtr(mj_makeData(m)).get());
    for (int i = 0; i < num_robots_; ++i) {
      const Eigen::Vector2d w = wheel_set_points(i, commands[i]);
      for (int k = 0; k < 2; ++k) d->ctrl[impl_->robots[i].actuator[k]] = w[k];
    }
    const long n = std::max(1L, std::lround(dt / settings_.timestep));
    m->opt.timestep = dt / static_cast<double>(n);
    for (long k = 0; k < n; ++k) {
      mj_step(m, d);
      for (int c = 0; c < d->ncon; ++c) {
        const int b1 = m->body_rootid[m->geom_bodyid[d->contact[c].geom1]];
        const int b2 = m->body_rootid[m->geom_bodyid[d->contact[c].geom2]];
        if (b1 != 0 && b2 != 0 && b1 != b2) {
          ++s.contact_steps;
          break;
        }
      }
    }
  } catch (const MujocoError&) {
    s.failed = true;
  }
  if (d->warning[mjWARN_BADQACC].number > 0) s.failed = true;  // MuJoCo reset the data
}

UnicycleState MujocoPlant::do_robot_state(const PlantState& state, int i) const {
  const MujocoState& s = as_state(state);
  if (s.failed) return UnicycleState::Constant(std::numeric_limits<double>::quiet_NaN());
  const RobotIds& r = impl_->robots[i];
  const mjtNum* q = s.data->qpos + r.qpos;
  const mjtNum* qv = s.data->qvel + r.qvel;
  // Heading: the yaw of the body's quaternion (w, x, y, z).
  const double phi =
      std::atan2(2.0 * (q[3] * q[6] + q[4] * q[5]), 1.0 - 2.0 * (q[5] * q[5] + q[6] * q[6]));
  mjtNum omega_world[3];
  mju_rotVecQuat(omega_world, qv + 3, q + 3);
  UnicycleState x;
  x << q[0], q[1], phi, std::cos(phi) * qv[0] + std::sin(phi) * qv[1], omega_world[2];
  return x;
}

Eigen::Vector2d MujocoPlant::wheel_speeds(const PlantState& state, int i) const {
  const MujocoState& s = as_state(state);
  const RobotIds& r = impl_->robots.at(i);
  return Eigen::Vector2d(s.data->qvel[r.wheel_dof[0]], s.data->qvel[r.wheel_dof[1]]);
}

long MujocoPlant::robot_contact_steps(const PlantState& state) const {
  return as_state(state).contact_steps;
}

}  // namespace rendezvous
