#include "fitbench/scenes/scene_file.h"

#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <yaml-cpp/yaml.h>

#include "fitbench/meshes/connector.h"
#include "fitbench/meshes/thread.h"
#include "fitbench/common/text.h"
#include "fitbench/scenes/scene_ranges.h"
#include "fitbench/scenes/yaml_reader.h"
#include "fitbench/common/text.h"

namespace fitbench::scenes {

namespace {

[[noreturn]] void raiseSceneError(const std::string& message) { throw SceneError(message); }

YAML::Node child(const YAML::Node& map, const std::string& key) { return YamlReader::child(map, key); }

JointSide side(const YamlReader& r, const YAML::Node& map, const std::string& prefix, const std::string& key,
               JointSide def) {
  const std::string t = r.text(map, prefix, key, def == JointSide::kLink ? "link" : "motor");
  if (t == "link") return JointSide::kLink;
  if (t == "motor") return JointSide::kMotor;
  r.fail(child(map, key), prefix + "." + key, "expected link or motor, got '" + t + "'");
}

Isometry3 pose(const Eigen::VectorXd& xyz, const Eigen::VectorXd& rpy) {
  Isometry3 X = Isometry3::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy(2), Vector3::UnitZ()) * Eigen::AngleAxisd(rpy(1), Vector3::UnitY()) *
                Eigen::AngleAxisd(rpy(0), Vector3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

// The `compliance:` section: `rigid`, `sourced`, or a mapping of elements that
// changes a preset (`preset:`, default: the scene default) element by element.
// (`compliance: rigid` is read as {preset: rigid}, so overrides can add to it.)
void readCompliance(const YamlReader& r, const YAML::Node& root, ComplianceConfig& c, JointFriction& friction) {
  const YAML::Node n = child(root, "compliance");
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsMap())
    r.fail(n, "compliance", "expected rigid, sourced, exsler or a mapping of preset, joint, drive, sensor, grasp");
  r.known(n, "compliance", {"preset", "joint", "drive", "sensor", "grasp"});
  if (const YAML::Node p = child(n, "preset"); p.IsDefined()) {
    const std::string t = p.IsScalar() ? p.Scalar() : std::string("?");
    if (t == "rigid") {
      c = ComplianceConfig::rigid();
    } else if (t == "sourced") {
      c = ComplianceConfig::sourced();
    } else if (t == "exsler") {
      c = ComplianceConfig::exsler();
      friction = exslerFriction();
    } else {
      r.fail(p, "compliance" + std::string(n.Mark().line < 0 || p.Mark().line < 0 ? "" : ".preset"),
             "expected rigid, sourced or exsler, got '" + t + "'");
    }
  }
  const YAML::Node j = child(n, "joint");
  r.known(j, "compliance.joint",
          {"enabled", "stiffness_scale", "damping_ratio", "rotor_inertia_kg_m2", "friction_side", "encoder_side",
           "K1_Nm_rad", "K2_Nm_rad", "K3_Nm_rad", "T1_Nm", "T2_Nm", "friction", "link_damping_Nm_s_rad"});
  const std::string jp = "compliance.joint";
  c.joint.enabled = r.flag(j, jp, "enabled", c.joint.enabled);
  c.joint.stiffness_scale = r.number(j, jp, "stiffness_scale", c.joint.stiffness_scale);
  c.joint.damping_ratio = r.number(j, jp, "damping_ratio", c.joint.damping_ratio);
  c.joint.rotor_inertia_kg_m2 = r.vec(j, jp, "rotor_inertia_kg_m2", c.joint.rotor_inertia_kg_m2);
  for (int i = 0; i < 7; ++i)
    if (!(c.joint.rotor_inertia_kg_m2(i) > 0))
      r.fail(child(j, "rotor_inertia_kg_m2"), jp + ".rotor_inertia_kg_m2[" + std::to_string(i) + "]", "must be > 0");
  c.joint.friction_side = side(r, j, jp, "friction_side", c.joint.friction_side);
  c.joint.link_damping_Nms_rad = r.vec(j, jp, "link_damping_Nm_s_rad", c.joint.link_damping_Nms_rad);
  // The joints' friction (scenes/arm.h, JointFriction): levels per joint.
  if (const YAML::Node f = child(j, "friction"); f.IsDefined()) {
    const std::string fp = jp + ".friction";
    r.known(f, fp, {"coulomb_Nm", "breakaway_Nm", "stribeck_rad_s", "viscous_Nm_s_rad", "side"});
    const JointSide given = c.joint.friction_side;  // friction_side, or the preset's
    c.joint.friction_side = side(r, f, fp, "side", c.joint.friction_side);
    if (child(j, "friction_side").IsDefined() && child(f, "side").IsDefined() && given != c.joint.friction_side)
      r.fail(child(f, "side"), fp + ".side", "disagrees with compliance.joint.friction_side");
    const bool breakaway_given = child(f, "breakaway_Nm").IsDefined();
    friction.coulomb_Nm = r.vec(f, fp, "coulomb_Nm", friction.coulomb_Nm);
    friction.breakaway_Nm = r.vec(f, fp, "breakaway_Nm", breakaway_given ? friction.breakaway_Nm : friction.coulomb_Nm);
    friction.stribeck_rad_s = r.vec(f, fp, "stribeck_rad_s", friction.stribeck_rad_s);
    friction.viscous_Nms_rad = r.vec(f, fp, "viscous_Nm_s_rad", friction.viscous_Nms_rad);
    for (int i = 0; i < 7; ++i)
      if (friction.breakaway_Nm(i) < friction.coulomb_Nm(i))
        r.fail(child(f, "breakaway_Nm"), fp + ".breakaway_Nm[" + std::to_string(i) + "]",
               "must be >= coulomb_Nm (" + numberText(friction.coulomb_Nm(i)) + ")");
  }
  c.joint.encoder_side = side(r, j, jp, "encoder_side", c.joint.encoder_side);
  Vector7 K1, K2, K3, T1, T2;
  for (int i = 0; i < 7; ++i) {
    const GearStiffness& g = c.joint.gear[i];
    K1(i) = g.K1_Nm_rad, K2(i) = g.K2_Nm_rad, K3(i) = g.K3_Nm_rad, T1(i) = g.T1_Nm, T2(i) = g.T2_Nm;
  }
  K1 = r.vec(j, jp, "K1_Nm_rad", K1);
  K2 = r.vec(j, jp, "K2_Nm_rad", K2);
  K3 = r.vec(j, jp, "K3_Nm_rad", K3);
  T1 = r.vec(j, jp, "T1_Nm", T1);
  T2 = r.vec(j, jp, "T2_Nm", T2);
  for (int i = 0; i < 7; ++i) {
    c.joint.gear[i] = {K1(i), K2(i), K3(i), T1(i), T2(i)};
    if (!c.joint.gear[i].valid())
      r.fail(j, jp, "joint " + std::to_string(i + 1) + " needs K1, K2, K3 > 0 and 0 < T1 < T2");
  }
  const YAML::Node d = child(n, "drive");
  r.known(d, "compliance.drive", {"enabled", "bandwidth_hz", "delay_cycles"});
  c.drive.enabled = r.flag(d, "compliance.drive", "enabled", c.drive.enabled);
  c.drive.bandwidth_hz = r.number(d, "compliance.drive", "bandwidth_hz", c.drive.bandwidth_hz);
  c.drive.delay_cycles = r.integer(d, "compliance.drive", "delay_cycles", c.drive.delay_cycles);
  auto spatial = [&](const std::string& name, SpatialCompliance& s, const std::set<std::string>& extra) {
    const YAML::Node e = child(n, name);
    std::set<std::string> keys = {"enabled", "stiffness", "stiffness_scale", "damping_ratio"};
    keys.insert(extra.begin(), extra.end());
    const std::string p = "compliance." + name;
    r.known(e, p, keys);
    s.enabled = r.flag(e, p, "enabled", s.enabled);
    s.stiffness = r.vec(e, p, "stiffness", s.stiffness);
    for (int i = 0; i < 6; ++i)
      if (s.enabled && !(s.stiffness(i) > 0))
        r.fail(child(e, "stiffness").IsDefined() ? child(e, "stiffness") : n, p + ".stiffness[" + std::to_string(i) + "]",
               "must be > 0");
    s.stiffness_scale = r.number(e, p, "stiffness_scale", s.stiffness_scale);
    s.damping_ratio = r.number(e, p, "damping_ratio", s.damping_ratio);
    return e;
  };
  spatial("sensor", c.sensor, {});
  const YAML::Node g = spatial("grasp", c.grasp, {"center_m"});
  c.grasp.center_m = r.number(g, "compliance.grasp", "center_m", c.grasp.center_m);
  if (std::abs(c.grasp.center_m) > 0.5) r.fail(child(g, "center_m"), "compliance.grasp.center_m", "must be within ±0.5 m");
}

// The `tool:` section: how the part is held (compliance.h, ToolMount).
void readToolMount(const YamlReader& r, const YAML::Node& root, ComplianceConfig& c) {
  const YAML::Node t = child(root, "tool");
  r.known(t, "tool", {"mount", "adapter"});
  const std::string mount = r.text(t, "tool", "mount", "grasp");
  const YAML::Node a = child(t, "adapter");
  r.known(a, "tool.adapter", {"diameter_m", "length_m", "youngs_modulus_Pa", "poisson_ratio", "damping_ratio"});
  BoltedAdapter b;
  b.diameter_m = r.number(a, "tool.adapter", "diameter_m", b.diameter_m);
  b.length_m = r.number(a, "tool.adapter", "length_m", b.length_m);
  b.youngs_modulus_Pa = r.number(a, "tool.adapter", "youngs_modulus_Pa", b.youngs_modulus_Pa);
  b.poisson_ratio = r.number(a, "tool.adapter", "poisson_ratio", b.poisson_ratio);
  b.damping_ratio = r.number(a, "tool.adapter", "damping_ratio", b.damping_ratio);
  if (mount == "grasp") {
    if (a.IsDefined()) r.fail(a, "tool.adapter", "only with tool.mount: bolted");
  } else if (mount == "bolted") {
    if (!c.grasp.enabled)
      r.fail(child(t, "mount"), "tool.mount",
             "bolted replaces the grasp element, which is off here (compliance.grasp.enabled: false): the part is "
             "already rigid on the tool");
    c.boltPart(b);
  } else {
    r.fail(child(t, "mount"), "tool.mount", "expected grasp or bolted, got '" + mount + "'");
  }
}

// A copy without source positions (parsed from a string, nodes say line 0), so
// that errors about it name the override.
YAML::Node unmarked(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  if (n.IsSequence()) {
    YAML::Node s(YAML::NodeType::Sequence);
    for (const auto& e : n) s.push_back(unmarked(e));
    return s;
  }
  if (n.IsMap()) {
    YAML::Node m(YAML::NodeType::Map);
    for (const auto& kv : n) m[kv.first.Scalar()] = unmarked(kv.second);
    return m;
  }
  return YAML::Node(YAML::NodeType::Null);
}

// Sets root[path] = value, making mappings along the path.
void applyOverride(YAML::Node node, const std::vector<std::string>& path, std::size_t i, const YAML::Node& value,
                   const SceneOverride& o) {
  if (!node.IsMap())
    throw SceneError("--set " + o.text() + ": '" + path[i - 1] + "' is not a mapping in the scene (it is a value)");
  if (i + 1 == path.size()) {
    node[path[i]] = value;
    return;
  }
  YAML::Node next = node[path[i]];
  if (!next.IsDefined() || next.IsNull()) {
    node[path[i]] = YAML::Node(YAML::NodeType::Map);
    next = node[path[i]];
  }
  applyOverride(next, path, i + 1, value, o);
}

}  // namespace

SceneOverride parseSceneOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw SceneError("--set '" + text + "': expected DOTTED.KEY=VALUE, e.g. compliance.joint.stiffness_scale=0.5");
  SceneOverride o{text.substr(0, eq), text.substr(eq + 1)};
  std::size_t start = 0;
  while (true) {
    const auto dot = o.key.find('.', start);
    const std::string part = o.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw SceneError("--set '" + text + "': empty key part in '" + o.key + "'");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return o;
}

namespace {
std::string& dataDirectoryHint() {
  static std::string hint;
  return hint;
}
}  // namespace

void setDataDirectoryHint(const std::string& dir) { dataDirectoryHint() = dir; }

std::string dataDirectory() {
  namespace fs = std::filesystem;
  const auto holdsData = [](const fs::path& d) {
    std::error_code ec;
    return fs::is_directory(d / "scenes", ec) && fs::is_directory(d / "bench" / "suites", ec);
  };
  if (const char* env = std::getenv("FITBENCH_DATA_DIR"); env && *env) return env;
  if (!dataDirectoryHint().empty() && holdsData(dataDirectoryHint())) return dataDirectoryHint();
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "fitbench";
    if (holdsData(installed)) return installed.string();
  }
  return FITBENCH_SOURCE_DATA_DIR;
}

std::string sceneDirectory() { return dataDirectory() + "/scenes"; }

std::string scenePath(const std::string& name) {
  namespace fs = std::filesystem;
  if (fs::exists(name)) return name;
  const fs::path p = fs::path(sceneDirectory()) / (name + ".yaml");
  if (fs::exists(p)) return p.string();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(sceneDirectory()))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  const std::string list = joinComma(names);
  throw SceneError("unknown scene '" + name + "' (no such file, and not one of: " + list + ")");
}

PegInHoleConfig loadPegInHoleScene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  const YamlReader r(path, raiseSceneError, &sceneRanges(), &overrides);
  YAML::Node root = r.load();
  if (!root.IsMap()) r.fail(root, "(top level)", "expected a mapping");
  auto presetForm = [](YAML::Node parent) {  // compliance: NAME -> compliance: {preset: NAME}
    YAML::Node c = parent["compliance"];
    if (c.IsDefined() && c.IsScalar()) {
      YAML::Node m(YAML::NodeType::Map);
      m["preset"] = c;
      parent["compliance"] = m;
    }
  };
  presetForm(root);
  for (const SceneOverride& o : overrides) {
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw SceneError(path + ": --set " + o.text() + ": the value is not YAML: " + e.msg);
    }
    const YAML::Node fresh = unmarked(value);
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
      const auto dot = o.key.find('.', start);
      parts.push_back(o.key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    applyOverride(root, parts, 0, fresh, o);
    presetForm(root);
  }
  r.known(root, "", {"robot", "fixture", "parts", "contact", "start", "physics", "sensor", "encoders", "spindle", "drive",
                     "compliance", "tool"});
  PegInHoleConfig c;
  const auto dir = std::filesystem::path(path).parent_path();

  const YAML::Node robot = child(root, "robot");
  r.known(robot, "robot", {"urdf", "base_xyz", "base_rpy", "joint_friction", "payload_known"});
  const std::string urdf = r.text(robot, "robot", "urdf", "robots/panda_ft.urdf");
  c.sim.arm.urdf_path = std::filesystem::path(urdf).is_absolute() ? urdf : (dir / urdf).string();
  if (!std::filesystem::exists(c.sim.arm.urdf_path))
    r.fail(child(robot, "urdf").IsDefined() ? child(robot, "urdf") : root, "robot.urdf", "no such file '" + c.sim.arm.urdf_path + "'");
  c.sim.arm.X_WB = pose(r.vec(robot, "robot", "base_xyz", Eigen::Vector3d::Zero()),
                        r.vec(robot, "robot", "base_rpy", Eigen::Vector3d::Zero()));
  c.sim.arm.friction.enabled = r.flag(robot, "robot", "joint_friction", true);
  c.sim.payload_known = r.flag(robot, "robot", "payload_known", true);

  const YAML::Node fixture = child(root, "fixture");
  r.known(fixture, "fixture", {"hole_xyz", "hole_rpy"});
  c.X_WH = pose(r.vec(fixture, "fixture", "hole_xyz", Eigen::Vector3d(-0.216, -0.340, 0.20)),
                r.vec(fixture, "fixture", "hole_rpy", Eigen::Vector3d::Zero()));

  const YAML::Node parts = child(root, "parts");
  r.known(parts, "parts",
          {"shape", "fit", "nominal_mm", "realization", "seed", "peg_length_m", "hole_depth_m", "peg_chamfer_m",
           "hole_chamfer_m", "block_width_m", "block_height_m", "peg_density_kg_m3", "peg_offset_um",
           "hole_offset_um", "connector", "thread"});
  auto& p = c.parts;
  try {
    p.shape = meshes::parsePairShape(r.text(parts, "parts", "shape", "round"));
  } catch (const meshes::FitError& e) {
    r.fail(child(parts, "shape"), "parts.shape", e.what());
  }
  p.fit = r.text(parts, "parts", "fit", "H7/h6");
  p.nominal_mm = r.number(parts, "parts", "nominal_mm", 20);
  try {
    meshes::evaluateFit(p.fit, p.nominal_mm);
  } catch (const meshes::FitError& e) {
    r.fail(child(parts, "fit").IsDefined() ? child(parts, "fit") : root, "parts.fit", e.what());
  }
  try {
    p.realization = meshes::parseRealization(r.text(parts, "parts", "realization", "mid"));
  } catch (const meshes::FitError& e) {
    r.fail(child(parts, "realization"), "parts.realization", e.what());
  }
  p.seed = r.seed(parts, "parts", "seed", 0);
  p.peg_length_m = r.number(parts, "parts", "peg_length_m", p.peg_length_m);
  p.hole_depth_m = r.number(parts, "parts", "hole_depth_m", p.hole_depth_m);
  p.peg_chamfer_m = r.number(parts, "parts", "peg_chamfer_m", p.peg_chamfer_m);
  p.hole_chamfer_m = r.number(parts, "parts", "hole_chamfer_m", p.hole_chamfer_m);
  p.block_width_m = r.number(parts, "parts", "block_width_m", p.block_width_m);
  p.block_height_m = r.number(parts, "parts", "block_height_m", p.block_height_m);
  p.peg_offset_um = r.number(parts, "parts", "peg_offset_um", 0);
  p.hole_offset_um = r.number(parts, "parts", "hole_offset_um", 0);
  c.peg_density_kg_m3 = r.number(parts, "parts", "peg_density_kg_m3", c.peg_density_kg_m3);
  c.connector = r.text(parts, "parts", "connector", "");
  if (!c.connector.empty()) {
    try {
      meshes::makeConnectorPair(c.connector);
    } catch (const meshes::FitError& e) {
      r.fail(child(parts, "connector"), "parts.connector", e.what());
    }
  }
  c.thread = r.text(parts, "parts", "thread", "");
  if (!c.thread.empty()) {
    if (!c.connector.empty()) r.fail(child(parts, "thread"), "parts.thread", "cannot be combined with parts.connector");
    try {
      meshes::metricCoarseThread(c.thread);
    } catch (const meshes::FitError& e) {
      r.fail(child(parts, "thread"), "parts.thread", e.what());
    }
  }
  if (c.connector.empty() && c.thread.empty()) {
    // The pair's own checks, at the line of the field they name.
    try {
      meshes::checkPartPairSpec(p);
    } catch (const InputError& e) {
      const std::string msg = e.what();
      std::string field;
      for (const char* f : {"peg_length_m", "hole_depth_m", "peg_chamfer_m", "hole_chamfer_m", "block_width_m",
                            "block_height_m", "hole_offset_um", "peg_offset_um"})
        if (field.empty() && msg.rfind(f, 0) == 0) field = f;
      const YAML::Node at = !field.empty() && child(parts, field).IsDefined() ? child(parts, field) : parts;
      r.fail(at.IsDefined() ? at : root, "parts" + (field.empty() ? std::string() : "." + field), msg);
    }
  }

  const YAML::Node contact = child(root, "contact");
  r.known(contact, "contact",
          {"friction", "restitution", "threshold_m", "max_contacts", "sample_spacing_around_m",
           "sample_spacing_along_m"});
  c.contact.friction = r.number(contact, "contact", "friction", c.contact.friction);
  c.contact.restitution = r.number(contact, "contact", "restitution", c.contact.restitution);
  c.contact.threshold_m = r.number(contact, "contact", "threshold_m", c.contact.threshold_m);
  c.contact.max_contacts = r.integer(contact, "contact", "max_contacts", c.contact.max_contacts);
  c.contact.sample_spacing_around_m =
      r.number(contact, "contact", "sample_spacing_around_m", c.contact.sample_spacing_around_m);
  c.contact.sample_spacing_along_m =
      r.number(contact, "contact", "sample_spacing_along_m", c.contact.sample_spacing_along_m);

  const YAML::Node start = child(root, "start");
  r.known(start, "start", {"approach_m", "offset_m", "misalign_rad", "yaw_rad", "seating", "handover_s", "rest_window_s",
                           "rest_speed_m_s", "rest_band_N", "slide_m"});
  const std::string seating = r.text(start, "start", "seating", "auto");
  if (seating == "auto")
    c.seating = PegInHoleConfig::Seating::kAuto;
  else if (seating == "scripted")
    c.seating = PegInHoleConfig::Seating::kScripted;
  else if (seating == "impedance")
    c.seating = PegInHoleConfig::Seating::kImpedance;
  else if (seating == "none")
    c.seating = PegInHoleConfig::Seating::kNone;
  else
    r.fail(child(start, "seating"), "start.seating", "expected auto, scripted, impedance or none, got '" + seating + "'");
  auto& h = c.handover;
  h.handover_s = r.number(start, "start", "handover_s", h.handover_s);
  h.rest_window_s = r.number(start, "start", "rest_window_s", h.rest_window_s);
  h.rest_speed_m_s = r.number(start, "start", "rest_speed_m_s", h.rest_speed_m_s);
  h.rest_band_N = r.number(start, "start", "rest_band_N", h.rest_band_N);
  h.slide_m = r.number(start, "start", "slide_m", h.slide_m);
  c.yaw_rad = r.number(start, "start", "yaw_rad", 0.0);
  c.approach_m = r.number(start, "start", "approach_m", c.approach_m);
  if (c.approach_m <= -c.parts.hole_depth_m)
    r.fail(child(start, "approach_m").IsDefined() ? child(start, "approach_m") : start, "start.approach_m",
           "must be above the hole's floor: below the entry by less than parts.hole_depth_m = " +
               std::to_string(c.parts.hole_depth_m) + " m");
  c.offset_m = r.vec(start, "start", "offset_m", Eigen::Vector2d::Zero());
  c.misalign_rad = r.vec(start, "start", "misalign_rad", Eigen::Vector2d(0.02, 0.02));

  const YAML::Node physics = child(root, "physics");
  r.known(physics, "physics", {"substeps", "solver_iterations", "erp", "actuation_delay", "fast_contact_rows"});
  c.sim.loop.substeps = r.integer(physics, "physics", "substeps", c.sim.loop.substeps);
  c.sim.solver.iterations =
      r.integer(physics, "physics", "solver_iterations", c.sim.solver.iterations);
  c.sim.solver.erp = r.number(physics, "physics", "erp", c.sim.solver.erp);
  c.sim.loop.actuation_delay = r.flag(physics, "physics", "actuation_delay", false);
  c.sim.solver.fast_contact_rows = r.flag(physics, "physics", "fast_contact_rows", true);

  const YAML::Node sensor = child(root, "sensor");
  r.known(sensor, "sensor", {"sample_rate_hz", "lowpass_cutoff_hz", "noise_sigma", "bias", "resolution", "seed"});
  c.sim.ft.sample_rate_hz = r.number(sensor, "sensor", "sample_rate_hz", 1000);
  c.sim.ft.lowpass_cutoff_hz = r.number(sensor, "sensor", "lowpass_cutoff_hz", 0);
  c.sim.ft.noise_sigma = r.vec(sensor, "sensor", "noise_sigma", Vector6::Zero());
  c.sim.ft.bias = r.vec(sensor, "sensor", "bias", Vector6::Zero());
  c.sim.ft.resolution = r.vec(sensor, "sensor", "resolution", Vector6::Zero());
  c.sim.ft.seed = r.seed(sensor, "sensor", "seed", 1);

  const YAML::Node spindle = child(root, "spindle");
  r.known(spindle, "spindle", {"enabled", "rotor_mass_kg", "rotor_radius_m", "rotor_length_m", "reflected_inertia_kg_m2"});
  auto& sp = c.sim.arm.spindle;
  sp.enabled = r.flag(spindle, "spindle", "enabled", false);
  sp.rotor_mass_kg = r.number(spindle, "spindle", "rotor_mass_kg", sp.rotor_mass_kg);
  sp.rotor_radius_m = r.number(spindle, "spindle", "rotor_radius_m", sp.rotor_radius_m);
  sp.rotor_length_m = r.number(spindle, "spindle", "rotor_length_m", sp.rotor_length_m);
  sp.reflected_inertia_kg_m2 =
      r.number(spindle, "spindle", "reflected_inertia_kg_m2", sp.reflected_inertia_kg_m2);

  const YAML::Node drive = child(root, "drive");
  r.known(drive, "drive",
          {"turns", "rate_rad_s", "torque_limit_Nm", "advance_tolerance", "max_tilt_rad", "max_start_turns", "jam_cycles"});
  auto& d = c.drive;
  d.enabled = drive.IsDefined();
  if (d.enabled) {
    if (c.thread.empty()) r.fail(drive, "drive", "needs parts.thread (a screw to drive)");
    if (!sp.enabled) r.fail(drive, "drive", "needs spindle.enabled: true (the tool that turns the screw)");
  }
  d.turns = r.number(drive, "drive", "turns", d.turns);
  d.rate_rad_s = r.number(drive, "drive", "rate_rad_s", d.rate_rad_s);
  if (d.rate_rad_s == 0) r.fail(child(drive, "rate_rad_s"), "drive.rate_rad_s", "must be non-zero");
  d.torque_limit_Nm = r.number(drive, "drive", "torque_limit_Nm", d.torque_limit_Nm);
  d.limits.tolerance = r.number(drive, "drive", "advance_tolerance", d.limits.tolerance);
  d.limits.max_tilt_rad = r.number(drive, "drive", "max_tilt_rad", d.limits.max_tilt_rad);
  d.limits.max_start_turns = r.number(drive, "drive", "max_start_turns", d.limits.max_start_turns);
  d.limits.jam_cycles = r.integer(drive, "drive", "jam_cycles", d.limits.jam_cycles);

  const YAML::Node enc = child(root, "encoders");
  r.known(enc, "encoders", {"counts_per_rev"});
  c.sim.encoders.counts_per_rev = r.number(enc, "encoders", "counts_per_rev", 524288);

  // A scene file's robot is the compliant one unless it says otherwise (the C++
  // configurations stay rigid: the physics tests of parts and contact use them).
  c.sim.arm.compliance = ComplianceConfig::sourced();
  readCompliance(r, root, c.sim.arm.compliance, c.sim.arm.friction);
  readToolMount(r, root, c.sim.arm.compliance);
  if (c.sim.arm.compliance.drive.enabled && c.sim.loop.actuation_delay)
    r.fail(child(physics, "actuation_delay"), "physics.actuation_delay",
           "with compliance.drive on, its delay is compliance.drive.delay_cycles");
  return c;
}

}  // namespace fitbench::scenes
