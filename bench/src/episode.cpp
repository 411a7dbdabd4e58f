#include "fitbench/bench/episode.h"
#include "fitbench/bench/ranges.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "fitbench/common/json.h"
#include "fitbench/bench/replay.h"
#include "fitbench/common/input_error.h"
#include "fitbench/bench/stats.h"
#include "fitbench/meshes/iso286.h"
#include "fitbench/meshes/thread.h"
#include "fitbench/scenes/peg_in_hole.h"

#ifndef FITBENCH_CODE_VERSION
#define FITBENCH_CODE_VERSION "unknown"
#endif

namespace fitbench::bench {

namespace {

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", x + 0.0);
  return b;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One text per YAML value: scalars as written, collections in flow style.
std::string canonicalYaml(const std::string& text) {
  const YAML::Node n = YAML::Load(text);
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

scenes::PegInHoleConfig sceneConfig(const EpisodeOptions& opt, const std::string& path) {
  scenes::PegInHoleConfig cfg = scenes::loadPegInHoleScene(path, opt.set);
  if (scenes::makeMatingPair(cfg.parts, cfg.connector, cfg.thread)->gradedByFit()) {  // others are nominal
    if (!opt.fit.empty()) cfg.parts.fit = opt.fit;
    if (opt.diameter_mm > 0) cfg.parts.nominal_mm = opt.diameter_mm;
    if (!opt.realization.empty()) cfg.parts.realization = meshes::parseRealization(opt.realization);
  }
  cfg.parts.seed = opt.seed;
  cfg.sim.ft.seed = opt.seed + 1;
  if (opt.has_misalign) cfg.misalign_rad = opt.misalign_rad;
  if (opt.has_offset) cfg.offset_m = opt.offset_m;
  return cfg;
}

// Controller models by URDF path, to validate parameters without building a world.
std::shared_ptr<const controllers::RobotModel> modelFor(const std::string& urdf) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const controllers::RobotModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& m = cache[urdf];
  if (!m) m = std::make_shared<controllers::RobotModel>(controllers::RobotModel::fromUrdfFile(urdf));
  return m;
}

}  // namespace

const char* codeVersion() { return FITBENCH_CODE_VERSION; }

ResolvedEpisode resolveEpisode(const EpisodeOptions& in) {
  ResolvedEpisode r;
  r.options = in;
  EpisodeOptions& o = r.options;
  r.scene_path = scenes::scenePath(o.scene);
  // Every numeric option against its range (ranges.h): one table for suites and the CLI.
  if (o.diameter_mm != -1 && o.diameter_mm != 0) checkRange("diameter_mm", o.diameter_mm);
  checkRange("max_duration_s", o.max_duration_s);
  checkRange("time_limit_s", o.time_limit_s, o.max_duration_s);
  checkRange("settle_s", o.settle_s, o.max_duration_s);
  checkRange("settle_push_N", o.settle_push_N);
  checkRange("budget_us", o.budget_us);
  for (double w : {o.misalign_rad.x(), o.misalign_rad.y()}) checkRange("misalign_rad", w);
  for (double d : {o.offset_m.x(), o.offset_m.y()}) checkRange("offset_m", d);
  const scenes::PegInHoleConfig cfg = sceneConfig(o, r.scene_path);  // throws naming the scene field
  // The pair names what the episode records: a fit (throws naming it), a
  // connector's or a thread's name; the size; the realization or "nominal".
  const auto pair = scenes::makeMatingPair(cfg.parts, cfg.connector, cfg.thread);
  o.fit = pair->fitName();
  o.diameter_mm = pair->nominal_mm();
  o.realization = pair->realizationName();
  o.misalign_rad = cfg.misalign_rad;
  o.offset_m = cfg.offset_m;
  o.has_misalign = o.has_offset = true;
  // The controller validates its parameters when it is built; build one on a model
  // of the scene's robot (cheap: no world).
  auto& registry = controllers::ControllerRegistry::instance();
  if (!registry.find(o.controller)) throw controllers::ConfigError("unknown controller '" + o.controller + "'");
  registry.create(o.controller, o.params, modelFor(cfg.sim.arm.urdf_path), cfg.sim.loop.period_s);

  JsonObject params;
  for (const auto& [k, v] : o.params.numbers()) params.add(k, v);
  for (const auto& [k, v] : o.params.strings()) params.add(k, v);
  // Overrides in their order, values in a canonical YAML form.
  std::string set = "[";
  for (std::size_t i = 0; i < o.set.size(); ++i) {
    o.set[i].value = canonicalYaml(o.set[i].value);
    set += (i ? ", [" : "[") + jsonString(o.set[i].key) + ", " + jsonString(o.set[i].value) + "]";
  }
  set += "]";
  JsonObject rules;
  rules.add("estop_force_N", o.rules.estop_force_N).add("estop_torque_Nm", o.rules.estop_torque_Nm)
      .add("inserted_tolerance_m", o.rules.inserted_tolerance_m)
      .add("inserted_max_lateral_m", o.rules.inserted_max_lateral_m).add("stuck_window_s", o.rules.stuck_window_s)
      .add("stuck_progress_m", o.rules.stuck_progress_m);
  JsonObject j;
  j.add("scene", o.scene).add("scene_sha", fnv1aHex(readFile(r.scene_path))).add("fit", o.fit)
      .add("diameter_mm", o.diameter_mm).add("realization", o.realization).add("controller", o.controller)
      .addRaw("params", params.str()).add("seed", static_cast<unsigned long long>(o.seed))
      .add("misalign_rad", std::vector<double>{o.misalign_rad.x(), o.misalign_rad.y()})
      .add("offset_m", std::vector<double>{o.offset_m.x(), o.offset_m.y()}).add("time_limit_s", o.time_limit_s)
      .add("settle_s", o.settle_s).add("settle_push_N", o.settle_push_N).add("budget_us", o.budget_us)
      .addRaw("rules", rules.str());
  if (!o.set.empty()) j.addRaw("set", set);  // absent when empty: earlier keys stay valid
  r.json = j.str();
  r.key = fnv1aHex(r.json + "|" + codeVersion());
  return r;
}

EpisodeOptions optionsFromConfig(const std::string& json, std::string* scene_sha) {
  YAML::Node j;
  try {
    j = YAML::Load(json);  // JSON is YAML
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("not an episode configuration: ") + e.what());
  }
  if (!j.IsMap() || !j["scene"] || !j["controller"]) throw InputError("not an episode configuration: " + json.substr(0, 80));
  EpisodeOptions o;
  try {  // a field missing or of another type (a row of an older schema, say)
    o.scene = j["scene"].as<std::string>();
    if (scene_sha) *scene_sha = j["scene_sha"] ? j["scene_sha"].as<std::string>() : "";
    o.fit = j["fit"].as<std::string>("");
    o.diameter_mm = j["diameter_mm"].as<double>(-1);
    o.realization = j["realization"].as<std::string>("");
    if (o.realization == "nominal") o.realization.clear();
    o.controller = j["controller"].as<std::string>();
    for (const auto& kv : j["params"]) {
      if (kv.second.IsSequence()) o.params.set(kv.first.as<std::string>(), kv.second.as<std::vector<double>>());
      else o.params.setString(kv.first.as<std::string>(), kv.second.as<std::string>());
    }
    o.seed = j["seed"].as<std::uint64_t>(0);
    const auto pair2 = [](const YAML::Node& n) { return Eigen::Vector2d(n[0].as<double>(), n[1].as<double>()); };
    o.misalign_rad = pair2(j["misalign_rad"]);
    o.offset_m = pair2(j["offset_m"]);
    o.has_misalign = o.has_offset = true;
    o.time_limit_s = j["time_limit_s"].as<double>();
    o.settle_s = j["settle_s"].as<double>();
    o.settle_push_N = j["settle_push_N"].as<double>();
    o.budget_us = j["budget_us"].as<double>();
    o.max_duration_s = 86400;
    const YAML::Node rules = j["rules"];
    o.rules.estop_force_N = rules["estop_force_N"].as<double>();
    o.rules.estop_torque_Nm = rules["estop_torque_Nm"].as<double>();
    o.rules.inserted_tolerance_m = rules["inserted_tolerance_m"].as<double>();
    o.rules.inserted_max_lateral_m = rules["inserted_max_lateral_m"].as<double>();
    o.rules.stuck_window_s = rules["stuck_window_s"].as<double>();
    o.rules.stuck_progress_m = rules["stuck_progress_m"].as<double>();
    for (const auto& kv : j["set"]) o.set.push_back({kv[0].as<std::string>(), kv[1].as<std::string>()});
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("episode configuration: a field is missing or malformed (") + e.what() + ")");
  }
  return o;
}

std::vector<std::pair<std::string, double>> EpisodeResult::metrics() const {
  return {{"depth_m", depth_m},
          {"max_depth_m", max_depth_m},
          {"target_depth_m", target_depth_m},
          {"time_to_insert_s", time_to_insert_s},
          {"peak_force_N", peak_force_N},
          {"peak_torque_Nm", peak_torque_Nm},
          {"peak_Fx_N", peak_abs_S[0]},
          {"peak_Fy_N", peak_abs_S[1]},
          {"peak_Fz_N", peak_abs_S[2]},
          {"peak_Tx_Nm", peak_abs_S[3]},
          {"peak_Ty_Nm", peak_abs_S[4]},
          {"peak_Tz_Nm", peak_abs_S[5]},
          {"rms_force_xy_N", rms_force_xy_N},
          {"rms_torque_xy_Nm", rms_torque_xy_Nm},
          {"port_energy_J", port_energy_J},
          {"max_port_energy_J", max_port_energy_J},
          {"max_passivity_residual_J", max_passivity_residual_J},
          {"max_penetration_m", max_penetration_m},
          {"radial_clearance_m", radial_clearance_m},
          {"sim_time_s", sim_time_s},
          {"wall_time_s", wall_time_s},
          {"rtf", rtf},
          {"latency_p50_us", latency_p50_us},
          {"latency_p99_us", latency_p99_us},
          {"latency_p999_us", latency_p999_us},
          {"latency_max_us", latency_max_us},
          {"over_budget", static_cast<double>(over_budget)},
          {"peak_axial_force_N", peak_axial_force_N},
          {"peak_lateral_force_N", peak_lateral_force_N},
          {"peak_lateral_torque_Nm", peak_lateral_torque_Nm},
          {"turns", turns},
          {"turns_engaged", turns_engaged},
          {"engaged_at_turns", engaged_at_turns},
          {"advance_per_turn_m", advance_per_turn_m},
          {"peak_drive_torque_Nm", peak_drive_torque_Nm},
          {"spec_max_insertion_force_N", spec_max_insertion_force_N},
          {"max_latch_deflection_m", max_latch_deflection_m},
          {"latched", latched}};
}

std::string EpisodeResult::toJson() const {
  JsonObject lat;
  lat.add("p50", latency_p50_us).add("p99", latency_p99_us).add("p999", latency_p999_us).add("max", latency_max_us)
      .add("over_budget", over_budget);
  JsonObject j;
  j.add("outcome", outcome).add("reason", reason).add("success", success);
  for (const auto& [k, v] : metrics()) {
    if (k.rfind("latency_", 0) == 0 || k == "over_budget") continue;
    j.add(k, v);
  }
  j.addRaw("latency_us", lat.str());
  return j.str();
}

EpisodeResult runEpisode(const EpisodeOptions& in) {
  const ResolvedEpisode resolved = resolveEpisode(in);
  const EpisodeOptions& opt = resolved.options;
  const scenes::PegInHoleConfig cfg = sceneConfig(opt, resolved.scene_path);
  const double T = cfg.sim.loop.period_s;

  scenes::PegInHoleScene scene(cfg);
  auto& registry = controllers::ControllerRegistry::instance();
  auto ctrl = registry.create(opt.controller, opt.params, scene.sim().controllerModel(), T);
  std::ofstream trace;
  if (!opt.trace_csv.empty()) {
    trace.open(opt.trace_csv);
    if (!trace) throw std::runtime_error(opt.trace_csv + ": cannot write trace file");
    trace << "t_s,depth_m,lateral_m,tilt_rad,Fx_N,Fy_N,Fz_N,Tx_Nm,Ty_Nm,Tz_Nm,contacts,penetration_m,"
             "d_hat_Fx,d_hat_Fy,d_hat_Tx,d_hat_Ty,E_port_J,rho_J,latency_us,twist_rad,spindle_rate_rad_s,"
             "drive_torque_Nm,latch_deflection_m\n";
  }
  // Screw driving: the spindle is locked (at its clutch limit) while seating.
  scenes::Arm& arm = scene.sim().arm();
  const scenes::ScrewDrive& drive = cfg.drive;
  if (drive.enabled) arm.setSpindleCommand(0.0, drive.torque_limit_Nm);

  // Seating: a pose-holding push brings the peg to rest on the entry (the hole is
  // localized; docs/scenes.md, "Start of an episode"); then the controller under test
  // takes over. Nothing of this phase enters the metrics.
  long first_cycle = 0;
  if (opt.settle_s > 0) {
    controllers::Params sp;
    std::unique_ptr<controllers::Controller> settle;
    if (cfg.impedanceSeating()) {
      // Flexible joints: the stiff scripted hold would cross their resonances
      // (it e-stops). An impedance hold of the start pose feeds the push instead.
      sp.setString("roles", "hold,hold,feed,hold,hold,hold");
      sp.set("feed", std::vector<double>{0, 0, -opt.settle_push_N, 0, 0, 0});
      settle = registry.create("pd_l", sp, scene.sim().controllerModel(), T);
    } else {
      sp.set("push_N", opt.settle_push_N);
      settle = registry.create("scripted", sp, scene.sim().controllerModel(), T);
    }
    scene.sim().start(*settle);
    const long ns = static_cast<long>(std::llround(opt.settle_s / T));
    // The stiff hold wedges the peg at the chamfer. The compliant one can slide a
    // well-aligned peg on into the bore, which would leave the controller under
    // test nothing to do: it hands over once both chamfers are passed (the peg
    // seated), under the same feed the controllers apply. (A screw cannot slide
    // in: the spindle is locked, the thread holds it.)
    const double seated_m = scene.parts().peg_geometry.chamfer_m + scene.parts().hole_geometry.chamfer_m;
    const bool hand_over = cfg.impedanceSeating() && scene.pair().slidesWhenSeated();
    long k = 0;
    while (k < ns && !(hand_over && scene.state().depth_m >= seated_m)) {
      scene.cycle(*settle);
      ++k;
    }
    first_cycle = k;
  }

  EpisodeResult r;
  r.target_depth_m = scene.targetDepth_m();
  r.radial_clearance_m = scene.parts().radial_clearance_m;
  r.spec_max_insertion_force_N = scene.maxInsertionForce_N();
  scene.sim().start(*ctrl);
  const double t_start = scene.sim().time_s();
  const long n = static_cast<long>(std::llround(opt.time_limit_s / T));
  OutcomeClassifier classifier(opt.rules, r.target_depth_m, T, drive.enabled ? drive.turns : 0.0);
  std::optional<scenes::ThreadingMonitor> monitor;
  bool spun_up = false;
  if (drive.enabled) {
    // A right-hand thread goes in turning clockwise seen from above: negative twist.
    monitor.emplace(scene.pair().pitch_m(), drive.rate_rad_s > 0 ? -1.0 : 1.0, drive.limits);
    monitor->reset(scene.state().depth_m, scene.state().twist_rad);
    arm.setSpindleCommand(drive.rate_rad_s, drive.torque_limit_Nm);
  }
  std::optional<ReplayRecorder> replay;
  if (!opt.replay_html.empty()) replay.emplace(scene);
  const Matrix3 R_WH = cfg.X_WH.linear();
  double sum_f2 = 0, sum_t2 = 0;
  long cycles = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) {
    const auto status = scene.cycle(*ctrl);
    const auto& st = scene.state();
    const Vector6 F = scene.sim().sense().F_ext_S;
    const Vector7 qd = scene.sim().arm().qd();
    CycleSample s;
    s.t_s = scene.sim().time_s() - t_start;
    s.depth_m = st.depth_m;
    s.lateral_m = st.lateral_m;
    s.F_ext = F;
    s.max_joint_speed_rad_s = qd.allFinite() ? qd.cwiseAbs().maxCoeff() : NAN;
    s.penetration_m = st.penetration_m;
    s.controller_ok = status == controllers::UpdateStatus::kOk;
    s.latch_required = scene.latch() != nullptr;
    s.latched = st.latched;
    r.max_latch_deflection_m = std::max(r.max_latch_deflection_m, st.latch_deflection_m);
    r.latched = st.latched ? 1 : 0;
    if (monitor) {
      monitor->update(st.depth_m, st.twist_rad, st.tilt_rad);
      monitor->updateDrive(drive.rate_rad_s, arm.spindleRate_rad_s(), arm.spindleTorque_Nm(), drive.torque_limit_Nm);
      s.turns_engaged = monitor->turnsEngaged();
      s.cross_threaded = monitor->crossThreaded();
      s.cross_thread_reason = monitor->reason().c_str();
      spun_up = spun_up || std::abs(arm.spindleRate_rad_s()) >= 0.9 * std::abs(drive.rate_rad_s);
      if (spun_up) r.peak_drive_torque_Nm = std::max(r.peak_drive_torque_Nm, std::abs(arm.spindleTorque_Nm()));
    }
    const Outcome outcome = classifier.step(s);
    if (outcome == Outcome::kSimFault) break;
    ++cycles;
    const controllers::Diagnostics* d = ctrl->diagnostics();
    r.peak_force_N = std::max(r.peak_force_N, F.head<3>().norm());
    r.peak_torque_Nm = std::max(r.peak_torque_Nm, F.tail<3>().norm());
    for (int i = 0; i < 6; ++i) r.peak_abs_S[i] = std::max(r.peak_abs_S[i], std::abs(F(i)));
    const Matrix3 R_HS = R_WH.transpose() * arm.linkPose(cfg.sim.arm.sensor_link).linear();
    const Vector3 f_H = R_HS * F.head<3>(), t_H = R_HS * F.tail<3>();
    r.peak_axial_force_N = std::max(r.peak_axial_force_N, std::abs(f_H.z()));
    r.peak_lateral_force_N = std::max(r.peak_lateral_force_N, f_H.head<2>().norm());
    r.peak_lateral_torque_Nm = std::max(r.peak_lateral_torque_Nm, t_H.head<2>().norm());
    const Vector6 F_K = d ? d->F_ext_K : F;
    sum_f2 += F_K.head<2>().squaredNorm();
    sum_t2 += F_K.segment<2>(3).squaredNorm();
    if (d) {
      r.port_energy_J = d->port_energy_J;
      r.max_port_energy_J = std::max(r.max_port_energy_J, d->port_energy_J);
      r.max_passivity_residual_J = std::max(r.max_passivity_residual_J, d->passivity_residual_J);
    }
    r.max_depth_m = std::max(r.max_depth_m, st.depth_m);
    r.depth_m = st.depth_m;
    if (replay) {
      ReplayCycle rc;
      rc.t_s = s.t_s;
      rc.F_S = F;
      if (d) rc.d_hat_K = d->d_hat_K;
      rc.turns = monitor ? monitor->turnsEngaged() : 0;
      rc.drive_torque_Nm = arm.hasSpindle() ? arm.spindleTorque_Nm() : 0;
      replay->record(scene, rc);
    }
    if (trace) {
      const auto& lat = scene.sim().updateLatencies_us();
      trace << num(s.t_s) << ',' << num(st.depth_m) << ',' << num(st.lateral_m) << ',' << num(st.tilt_rad);
      for (int i = 0; i < 6; ++i) trace << ',' << num(F(i));
      trace << ',' << st.contacts << ',' << num(st.penetration_m);
      for (int i : {0, 1, 3, 4}) trace << ',' << num(d ? d->d_hat_K(i) : 0.0);
      trace << ',' << num(d ? d->port_energy_J : 0.0) << ',' << num(d ? d->passivity_residual_J : 0.0) << ','
            << num(lat.empty() ? 0.0 : lat.back()) << ',' << num(st.twist_rad) << ','
            << num(arm.hasSpindle() ? arm.spindleRate_rad_s() : 0.0) << ','
            << num(arm.hasSpindle() ? arm.spindleTorque_Nm() : 0.0) << ',' << num(st.latch_deflection_m) << '\n';
    }
    if (outcome == Outcome::kInserted || outcome == Outcome::kDriven) r.time_to_insert_s = s.t_s;
    if (outcome != Outcome::kRunning) break;
  }
  const Outcome outcome = classifier.outcome() == Outcome::kRunning ? Outcome::kTimeout : classifier.outcome();
  r.outcome = outcomeName(outcome);
  r.reason = outcome == Outcome::kTimeout ? "time limit reached" : classifier.reason();
  r.success = outcome == Outcome::kInserted || outcome == Outcome::kDriven;
  if (monitor) {
    r.turns = monitor->turns();
    r.turns_engaged = monitor->turnsEngaged();
    r.engaged_at_turns = monitor->engaged() ? monitor->engagedAtTurns() : -1;
    r.advance_per_turn_m = monitor->engaged() && r.turns_engaged > 0 ? monitor->advancePerTurn_m() : -1;
  }
  r.rms_force_xy_N = cycles ? std::sqrt(sum_f2 / cycles) : 0;
  r.rms_torque_xy_Nm = cycles ? std::sqrt(sum_t2 / cycles) : 0;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.sim_time_s = scene.sim().time_s() - t_start;
  r.rtf = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0;
  r.max_penetration_m = std::max(scene.maxPenetration_m(), scene.measurePenetration());
  if (!std::isfinite(r.max_penetration_m)) r.max_penetration_m = -1;
  const auto& all_lat = scene.sim().updateLatencies_us();
  const std::vector<float> lat(all_lat.begin() + std::min<long>(first_cycle, static_cast<long>(all_lat.size())),
                               all_lat.end());
  r.latency_p50_us = percentile(lat, 0.5);
  r.latency_p99_us = percentile(lat, 0.99);
  r.latency_p999_us = percentile(lat, 0.999);
  r.latency_max_us = lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end());
  const float budget = static_cast<float>(opt.budget_us);
  r.over_budget = std::count_if(lat.begin(), lat.end(), [budget](float x) { return x > budget; });
  if (replay)
    r.replay_bytes = replay->write(opt.replay_html,
                                   opt.replay_title.empty() ? opt.controller + " on " + opt.scene : opt.replay_title,
                                   r.outcome, r.reason, opt.replay_library);
  return r;
}

}  // namespace fitbench::bench
