#include "fitbench/bench/episode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <sstream>

#include "fitbench/scenes/peg_in_hole.h"

namespace fitbench::bench {

using controllers::Vector6;
using controllers::Vector7;

namespace {

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", x + 0.0);
  return b;
}

}  // namespace

std::string EpisodeResult::toJson() const {
  std::ostringstream o;
  o << "{\"outcome\": \"" << outcome << "\", \"success\": " << (success ? "true" : "false")
    << ", \"depth_m\": " << num(depth_m) << ", \"max_depth_m\": " << num(max_depth_m)
    << ", \"target_depth_m\": " << num(target_depth_m) << ", \"time_to_insert_s\": " << num(time_to_insert_s)
    << ", \"peak_force_N\": " << num(peak_force_N) << ", \"peak_torque_Nm\": " << num(peak_torque_Nm)
    << ", \"max_penetration_m\": " << num(max_penetration_m) << ", \"radial_clearance_m\": " << num(radial_clearance_m)
    << ", \"sim_time_s\": " << num(sim_time_s) << ", \"wall_time_s\": " << num(wall_time_s)
    << ", \"rtf\": " << num(rtf) << ", \"latency_us\": {\"p50\": " << num(latency_p50_us)
    << ", \"p99\": " << num(latency_p99_us) << ", \"max\": " << num(latency_max_us)
    << ", \"over_budget\": " << over_budget << "}}";
  return o.str();
}

EpisodeResult runEpisode(const EpisodeOptions& opt) {
  scenes::registerSceneControllers();
  scenes::PegInHoleConfig cfg = scenes::loadPegInHoleScene(scenes::scenePath(opt.scene));
  if (!opt.fit.empty()) cfg.parts.fit = opt.fit;
  if (opt.diameter_mm > 0) cfg.parts.nominal_mm = opt.diameter_mm;
  cfg.parts.seed = opt.seed;
  cfg.sim.ft.seed = opt.seed + 1;
  if (opt.has_misalign) cfg.misalign_rad = opt.misalign_rad;
  if (opt.has_offset) cfg.offset_m = opt.offset_m;
  if (!(opt.time_limit_s > 0)) throw std::invalid_argument("time limit must be > 0 s");
  meshes::evaluateFit(cfg.parts.fit, cfg.parts.nominal_mm);  // throws FitError naming the fit

  scenes::PegInHoleScene scene(cfg);
  auto ctrl = controllers::ControllerRegistry::instance().create(opt.controller, opt.params,
                                                                 scene.sim().controllerModel(), cfg.sim.loop.period_s);
  std::ofstream trace;
  if (!opt.trace_csv.empty()) {
    trace.open(opt.trace_csv);
    if (!trace) throw std::invalid_argument(opt.trace_csv + ": cannot write trace file");
    trace << "t_s,depth_m,lateral_m,tilt_rad,Fx_N,Fy_N,Fz_N,Tx_Nm,Ty_Nm,Tz_Nm,contacts,penetration_m,"
             "d_hat_Fx,d_hat_Fy,d_hat_Tx,d_hat_Ty,E_port_J,rho_J,latency_us\n";
  }

  EpisodeResult r;
  r.target_depth_m = scene.targetDepth_m();
  r.radial_clearance_m = scene.parts().radial_clearance_m;
  scene.sim().start(*ctrl);
  const long n = static_cast<long>(std::llround(opt.time_limit_s / cfg.sim.loop.period_s));
  const long window = static_cast<long>(std::llround(opt.stuck_window_s / cfg.sim.loop.period_s));
  std::deque<double> depth_history;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) {
    const auto status = scene.cycle(*ctrl);
    const auto& st = scene.state();
    const Vector6 F = scene.sim().sense().F_ext_S;
    const Vector7 qd = scene.sim().arm().qd();
    if (status != controllers::UpdateStatus::kOk || !F.allFinite() || !qd.allFinite() || !std::isfinite(st.depth_m) ||
        qd.cwiseAbs().maxCoeff() > 50.0 || st.penetration_m > 1e-3) {
      r.outcome = "sim_fault";
      break;
    }
    const double f = F.head<3>().norm(), tq = F.tail<3>().norm();
    r.peak_force_N = std::max(r.peak_force_N, f);
    r.peak_torque_Nm = std::max(r.peak_torque_Nm, tq);
    r.max_depth_m = std::max(r.max_depth_m, st.depth_m);
    r.depth_m = st.depth_m;
    if (trace) {
      const controllers::Diagnostics* d = ctrl->diagnostics();
      const auto& lat = scene.sim().updateLatencies_us();
      trace << num(scene.sim().time_s()) << ',' << num(st.depth_m) << ',' << num(st.lateral_m) << ','
            << num(st.tilt_rad);
      for (int i = 0; i < 6; ++i) trace << ',' << num(F(i));
      trace << ',' << st.contacts << ',' << num(st.penetration_m);
      for (int i : {0, 1, 3, 4}) trace << ',' << num(d ? d->d_hat_K(i) : 0.0);
      trace << ',' << num(d ? d->port_energy_J : 0.0) << ',' << num(d ? d->passivity_residual_J : 0.0) << ','
            << num(lat.empty() ? 0.0 : lat.back()) << '\n';
    }
    if (f > opt.estop_force_N || tq > opt.estop_torque_Nm) {
      r.outcome = "estop";
      break;
    }
    if (st.depth_m >= r.target_depth_m - opt.inserted_tolerance_m) {
      r.outcome = "inserted";
      r.time_to_insert_s = scene.sim().time_s();
      break;
    }
    depth_history.push_back(st.depth_m);
    if (static_cast<long>(depth_history.size()) > window) {
      depth_history.pop_front();
      const auto [lo, hi] = std::minmax_element(depth_history.begin(), depth_history.end());
      if (*hi - *lo < opt.stuck_progress_m && st.depth_m > 0) {
        r.outcome = "stuck";
        break;
      }
    }
  }
  if (r.outcome.empty()) r.outcome = "timeout";
  r.success = r.outcome == "inserted";
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.sim_time_s = scene.sim().time_s();
  r.rtf = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0;
  r.max_penetration_m = std::max(scene.maxPenetration_m(), scene.measurePenetration());
  const auto& lat = scene.sim().updateLatencies_us();
  r.latency_p50_us = percentile(lat, 0.5);
  r.latency_p99_us = percentile(lat, 0.99);
  r.latency_max_us = lat.empty() ? 0 : *std::max_element(lat.begin(), lat.end());
  r.over_budget = std::count_if(lat.begin(), lat.end(), [](float x) { return x > 1000.0f; });
  return r;
}

}  // namespace fitbench::bench
