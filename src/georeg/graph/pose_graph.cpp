#include "georeg/graph/pose_graph.h"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/graph/analytic_pair_cost.h"
#include "georeg/graph/cost_functors.h"
#include "georeg/graph/gnss_gate.h"
#include "georeg/graph/knot_window.h"
#include "georeg/graph/split_cost.h"
#include "georeg/graph/sqrt_information.h"

namespace georeg::graph {
namespace {

constexpr const char* kSource = "graph input";
/// Variance given to directions a refined pose's registration did not observe [m^2, rad^2].
constexpr double kUnobservedVariance = 1e6;

std::string entry(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

bool finite(const geometry::SE3d& T) { return T.q.coeffs().allFinite() && T.t.allFinite(); }

using KnotManifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>;

}  // namespace

const char* residual_type_name(ResidualType t) {
  switch (t) {
    case ResidualType::kAbsolutePose: return "absolute_pose";
    case ResidualType::kAbsolutePosition: return "absolute_position";
    case ResidualType::kOdometry: return "odometry";
    case ResidualType::kImu: return "imu";
    case ResidualType::kRelative: return "relative";
    case ResidualType::kBiasWalk: return "bias_walk";
    case ResidualType::kAnchorTilt: return "anchor_tilt";
    case ResidualType::kKnotPrior: return "knot_prior";
    case ResidualType::kSmoothness: return "smoothness";
  }
  return "?";
}

std::size_t GraphState::bias_index(double t) const {
  if (biases.size() <= 1 || bias_segment_s <= 0.0) return 0;
  const double s = std::floor((t - spline.t_min()) / bias_segment_s);
  if (!(s > 0.0)) return 0;
  return std::min(static_cast<std::size_t>(s), biases.size() - 1);
}

GraphState initial_state(const GraphInput& input, const GraphConfig& config) {
  if (input.scans.size() < 2)
    throw InputError(kSource, InputError::field("scans"),
                     "expected at least 2 scans with odometry poses, got " + std::to_string(input.scans.size()));
  std::vector<geometry::PoseSample> samples;
  samples.reserve(input.scans.size());
  for (std::size_t i = 0; i < input.scans.size(); ++i) {
    const ScanInput& s = input.scans[i];
    if (!std::isfinite(s.stamp) || !finite(s.T_odom_body))
      throw InputError(kSource, entry("scans", i), "expected a finite stamp and odometry pose");
    if (i > 0 && !(s.stamp > input.scans[i - 1].stamp))
      throw InputError(kSource, entry("scans", i),
                       "expected strictly increasing stamps, got " + std::to_string(s.stamp) + " after " +
                           std::to_string(input.scans[i - 1].stamp));
    samples.push_back({s.stamp, s.T_odom_body.normalized()});
  }
  geometry::SplineFitConfig fit;
  fit.dt_s = config.knot_dt_s;
  GraphState st;
  st.spline = geometry::fit_spline(samples, fit, kSource).spline;
  st.bias_segment_s = config.imu.bias_segment_s;
  std::size_t n_bias = 1;
  if (config.imu.bias_segment_s > 0.0)
    n_bias = static_cast<std::size_t>(std::floor((st.spline.t_max() - st.spline.t_min()) / config.imu.bias_segment_s)) + 1;
  std::array<double, 6> b0{};
  for (int k = 0; k < 3; ++k) {
    b0[k] = input.gyro_bias0[k];
    b0[3 + k] = input.accel_bias0[k];
  }
  if (!input.gyro_bias0.allFinite() || !input.accel_bias0.allFinite())
    throw InputError(kSource, InputError::field("gyro_bias0/accel_bias0"), "expected finite initial biases");
  st.biases.assign(n_bias, b0);
  if (input.T_a_initial) {
    if (!finite(*input.T_a_initial))
      throw InputError(kSource, InputError::field("T_a_initial"), "expected a finite anchor pose");
    st.set_T_a(*input.T_a_initial);
  }
  return st;
}

GraphProblem build_problem(GraphState& state, const GraphInput& input, const GraphConfig& config,
                           const std::vector<bool>& gnss_accepted, bool anchor_constant) {
  GraphProblem gp;
  gp.problem = std::make_unique<ceres::Problem>();
  ceres::Problem& P = *gp.problem;
  geometry::CubicBSpline& spline = state.spline;
  const std::size_t n_knots = spline.num_knots();
  std::vector<char> touched(n_knots, 0);

  auto* knot_manifold = new KnotManifold(ceres::EigenQuaternionManifold(), ceres::EuclideanManifold<3>());
  for (std::size_t k = 0; k < n_knots; ++k) P.AddParameterBlock(spline.knot_data(k), geometry::kKnotSize, knot_manifold);
  P.AddParameterBlock(state.anchor.data(), kAnchorSize, knot_manifold);
  if (anchor_constant) P.SetParameterBlockConstant(state.anchor.data());
  if (config.gauge == Gauge::kFixFirstKnot) {
    // Gauge: hold x_0 so T_a and X cannot drift together (see pose_graph.h).
    P.SetParameterBlockConstant(spline.knot_data(0));
    touched[0] = 1;
  }

  auto add = [&](ResidualType type, ceres::CostFunction* cost, double huber,
                 const std::vector<double*>& blocks) {
    ceres::LossFunction* loss = huber > 0.0 ? new ceres::HuberLoss(huber) : nullptr;
    gp.blocks.emplace_back(type, P.AddResidualBlock(cost, loss, blocks));
    ++gp.stats[static_cast<int>(type)].count;
  };
  auto knot_ptrs = [&](const std::vector<std::size_t>& knots) {
    std::vector<double*> v;
    for (std::size_t k : knots) {
      v.push_back(spline.knot_data(k));
      touched[k] = 1;
    }
    return v;
  };
  auto window_knots = [&](const KnotWindow& w) {
    return std::vector<std::size_t>{w.first_knot, w.first_knot + 1, w.first_knot + 2, w.first_knot + 3};
  };
  auto& st = gp.stats;

  // d_o and d_r: Log(T_meas^-1 T_X(t_a)^-1 T_X(t_b)).
  auto add_relative = [&](const std::vector<RelativeInput>& list, const char* name, ResidualType type,
                          double huber) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const RelativeInput& r = list[i];
      if (!finite(r.T_rel) || !std::isfinite(r.t_from) || !std::isfinite(r.t_to))
        throw InputError(kSource, entry(name, i), "expected finite times and relative pose");
      if (!spline.contains(r.t_from) || !spline.contains(r.t_to)) {
        ++st[static_cast<int>(type)].outside;
        continue;
      }
      const Eigen::MatrixXd U = sqrt_information_from_covariance(r.covariance, kSource, entry(name, i) + ".covariance");
      const KnotPair kp = knot_pair(knot_window(spline, r.t_from), knot_window(spline, r.t_to));
      RelativePoseCost f;
      f.slots_a = kp.slots_a;
      f.slots_b = kp.slots_b;
      f.u_a = kp.a.u;
      f.u_b = kp.b.u;
      f.T_meas_inv = r.T_rel.normalized().inverse();
      f.sqrt_information = U;
      ceres::CostFunction* cost = config.solver.analytic_jacobians
                                      ? make_analytic_pair_cost(f, kp.knots.size(), spline.dt())
                                      : make_split_pair_cost(f, kp.knots.size());
      add(type, cost, huber, knot_ptrs(kp.knots));
    }
  };
  add_relative(input.odometry, "odometry", ResidualType::kOdometry, config.huber.odometry);
  add_relative(input.relative, "relative", ResidualType::kRelative, config.huber.relative);

  // e_Delta between consecutive scans.
  if (config.imu.enabled && !input.imu.empty()) {
    for (auto& b : state.biases) P.AddParameterBlock(b.data(), kBiasSize);
    const Eigen::Vector3d g(0.0, 0.0, -config.imu.gravity_mps2);
    for (std::size_t i = 0; i < input.imu.size(); ++i) {
      const ImuInput& m = input.imu[i];
      if (!(m.t_to > m.t_from) || std::abs(m.preintegration.dt() - (m.t_to - m.t_from)) > 1e-6)
        throw InputError(kSource, entry("imu", i),
                         "expected t_to > t_from and a preintegration over t_to - t_from, got [" +
                             std::to_string(m.t_from) + ", " + std::to_string(m.t_to) + "] and dt " +
                             std::to_string(m.preintegration.dt()));
      if (!spline.contains(m.t_from) || !spline.contains(m.t_to)) {
        ++st[static_cast<int>(ResidualType::kImu)].outside;
        continue;
      }
      Eigen::Matrix<double, 9, 9> cov = m.preintegration.covariance() * config.imu.covariance_inflation;
      for (int k = 0; k < 3; ++k) {
        cov(k, k) += config.imu.min_sigma_p_m * config.imu.min_sigma_p_m;
        cov(3 + k, 3 + k) += config.imu.min_sigma_R_rad * config.imu.min_sigma_R_rad;
        cov(6 + k, 6 + k) += config.imu.min_sigma_v_mps * config.imu.min_sigma_v_mps;
      }
      const Eigen::MatrixXd U = sqrt_information_from_covariance(cov, kSource, entry("imu", i) + ".covariance");
      const KnotPair kp = knot_pair(knot_window(spline, m.t_from), knot_window(spline, m.t_to));
      ImuCost f;
      f.slots_a = kp.slots_a;
      f.slots_b = kp.slots_b;
      f.u_a = kp.a.u;
      f.u_b = kp.b.u;
      f.knot_dt = spline.dt();
      f.bias_block = static_cast<int>(kp.knots.size());
      f.preintegration = &m.preintegration;
      f.gravity = g;
      f.sqrt_information = U;
      std::vector<double*> blocks = knot_ptrs(kp.knots);
      blocks.push_back(state.biases[state.bias_index(m.t_from)].data());
      ceres::CostFunction* cost = config.solver.analytic_jacobians
                                      ? make_analytic_pair_cost(f, kp.knots.size(), spline.dt())
                                      : make_split_pair_cost(f, kp.knots.size());
      add(ResidualType::kImu, cost, config.huber.imu, blocks);
    }
    // Bias random walk between segments: sigma = rw * sqrt(segment length).
    const double T_seg = config.imu.bias_segment_s;
    for (std::size_t k = 0; k + 1 < state.biases.size(); ++k) {
      BiasWalkCost f;
      const double sg = config.imu.noise.gyro_bias_random_walk * std::sqrt(T_seg);
      const double sa = config.imu.noise.accel_bias_random_walk * std::sqrt(T_seg);
      for (int j = 0; j < 3; ++j) {
        f.inv_sigma[j] = 1.0 / sg;
        f.inv_sigma[3 + j] = 1.0 / sa;
      }
      add(ResidualType::kBiasWalk, make_cost<0, kBiasSize, kBiasSize>(f), 0.0,
          {state.biases[k].data(), state.biases[k + 1].data()});
    }
  }

  // d_a: refined GNSS poses.
  for (std::size_t i = 0; i < input.refined.size(); ++i) {
    const AbsolutePoseInput& a = input.refined[i];
    if (!finite(a.T_map_body) || !std::isfinite(a.t))
      throw InputError(kSource, entry("refined", i), "expected a finite time and pose");
    if (!spline.contains(a.t)) {
      ++st[static_cast<int>(ResidualType::kAbsolutePose)].outside;
      continue;
    }
    Eigen::VectorXd floor(6);
    floor << Eigen::Vector3d::Constant(config.refined.min_sigma_m * config.refined.min_sigma_m),
        Eigen::Vector3d::Constant(config.refined.min_sigma_rad * config.refined.min_sigma_rad);
    const Eigen::MatrixXd cov = covariance_from_information(a.information * config.refined.information_scale, floor,
                                                            kUnobservedVariance, kSource,
                                                            entry("refined", i) + ".information");
    AbsolutePoseCost f;
    const KnotWindow w = knot_window(spline, a.t);
    f.u = w.u;
    f.T_abs_inv = a.T_map_body.normalized().inverse();
    f.sqrt_information = sqrt_information_from_covariance(cov, kSource, entry("refined", i) + ".information");
    std::vector<double*> blocks = knot_ptrs(window_knots(w));
    blocks.push_back(state.anchor.data());
    add(ResidualType::kAbsolutePose, make_cost<4, kAnchorSize>(f), config.huber.absolute_pose, blocks);
  }

  // d_a,p: raw GNSS positions.
  const double gnss_weight = input.refined.empty() ? 1.0 : config.gnss.weight_with_refined;
  for (std::size_t i = 0; i < input.gnss.size(); ++i) {
    const AbsolutePositionInput& g = input.gnss[i];
    if (!g.p_map.allFinite() || !std::isfinite(g.t))
      throw InputError(kSource, entry("gnss", i), "expected a finite time and position");
    if (!spline.contains(g.t)) {
      ++st[static_cast<int>(ResidualType::kAbsolutePosition)].outside;
      continue;
    }
    if (!gnss_accepted.empty() && !gnss_accepted[i]) {
      ++st[static_cast<int>(ResidualType::kAbsolutePosition)].rejected;
      continue;
    }
    Eigen::Matrix3d cov = g.covariance * config.gnss.covariance_inflation;
    cov.diagonal().array() += config.gnss.min_sigma_m * config.gnss.min_sigma_m;
    cov /= gnss_weight;
    AbsolutePositionCost f;
    const KnotWindow w = knot_window(spline, g.t);
    f.u = w.u;
    f.p_abs = g.p_map;
    f.sqrt_information = sqrt_information_from_covariance(cov, kSource, entry("gnss", i) + ".covariance");
    std::vector<double*> blocks = knot_ptrs(window_knots(w));
    blocks.push_back(state.anchor.data());
    add(ResidualType::kAbsolutePosition, make_cost<4, kAnchorSize>(f), config.huber.absolute_position, blocks);
  }

  // Prior keeping T_a gravity aligned (both frames are).
  if (!anchor_constant && config.anchor_tilt_sigma_rad > 0.0) {
    AnchorTiltCost f;
    f.inv_sigma = 1.0 / config.anchor_tilt_sigma_rad;
    add(ResidualType::kAnchorTilt, make_cost<0, kAnchorSize>(f), 0.0, {state.anchor.data()});
  }

  // Smoothness of the knots (gauge invariant, see KnotSmoothnessCost).
  if (config.smoothness_sigma_m > 0.0 && config.smoothness_sigma_rad > 0.0) {
    KnotSmoothnessCost f;
    f.inv_sigma_p = 1.0 / config.smoothness_sigma_m;
    f.inv_sigma_R = 1.0 / config.smoothness_sigma_rad;
    for (std::size_t k = 1; k + 1 < n_knots; ++k)
      add(ResidualType::kSmoothness, make_cost<3>(f), 0.0,
          {spline.knot_data(k - 1), spline.knot_data(k), spline.knot_data(k + 1)});
  }

  // Knots without any edge (gaps in the data): a weak prior at their initial value.
  for (std::size_t k = 0; k < n_knots; ++k) {
    if (touched[k]) continue;
    ++gp.unconstrained_knots;
    KnotPriorCost f;
    f.prior = spline.knot(k);
    f.inv_sigma = 1.0 / config.unconstrained_knot_sigma;
    add(ResidualType::kKnotPrior, make_cost<1>(f), 0.0, {spline.knot_data(k)});
  }
  if (gp.unconstrained_knots > 0)
    gp.warnings.push_back(std::to_string(gp.unconstrained_knots) + " of " + std::to_string(n_knots) +
                          " knots have no constraint (data gap); held near their initial values by a weak prior");
  for (ResidualType t : {ResidualType::kOdometry, ResidualType::kImu, ResidualType::kAbsolutePose,
                         ResidualType::kAbsolutePosition, ResidualType::kRelative}) {
    if (st[static_cast<int>(t)].outside > 0)
      gp.warnings.push_back(std::to_string(st[static_cast<int>(t)].outside) + " " + residual_type_name(t) +
                            " constraints lie outside the scans' time span and were skipped");
  }
  return gp;
}

void evaluate_stats(GraphProblem& gp) {
  std::array<double, kNumResidualTypes> sum_sq{};
  std::array<std::size_t, kNumResidualTypes> dims{};
  for (auto& s : gp.stats) {
    s.rms_whitened = 0.0;
    s.max_whitened = 0.0;
  }
  std::vector<double> r;
  for (const auto& [type, id] : gp.blocks) {
    const int n = gp.problem->GetCostFunctionForResidualBlock(id)->num_residuals();
    r.resize(static_cast<std::size_t>(n));
    double cost = 0.0;
    gp.problem->EvaluateResidualBlock(id, false, &cost, r.data(), nullptr);
    double sq = 0.0;
    for (double x : r) sq += x * x;
    const int t = static_cast<int>(type);
    sum_sq[t] += sq;
    dims[t] += static_cast<std::size_t>(n);
    gp.stats[t].max_whitened = std::max(gp.stats[t].max_whitened, std::sqrt(sq));
  }
  for (std::size_t t = 0; t < kNumResidualTypes; ++t)
    if (dims[t] > 0) gp.stats[t].rms_whitened = std::sqrt(sum_sq[t] / static_cast<double>(dims[t]));
}

namespace {

ceres::Solver::Options solver_options(const SolverConfig& c) {
  ceres::Solver::Options o;
  o.max_num_iterations = c.max_iterations;
  o.num_threads = c.threads;
  o.function_tolerance = c.function_tolerance;
  o.gradient_tolerance = c.gradient_tolerance;
  o.parameter_tolerance = c.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.initial_trust_region_radius = c.initial_trust_region_radius;
  if (c.trust_region == "levenberg_marquardt")
    o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  else if (c.trust_region == "dogleg")
    o.trust_region_strategy_type = ceres::DOGLEG;
  else
    throw InputError("graph config", InputError::field("solver.trust_region"),
                     "expected levenberg_marquardt or dogleg, got '" + c.trust_region + "'");
  if (c.linear_solver == "sparse_normal_cholesky")
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  else if (c.linear_solver == "sparse_schur")
    o.linear_solver_type = ceres::SPARSE_SCHUR;
  else if (c.linear_solver == "dense_qr")
    o.linear_solver_type = ceres::DENSE_QR;
  else
    throw InputError("graph config", InputError::field("solver.linear_solver"),
                     "expected sparse_normal_cholesky, sparse_schur or dense_qr, got '" + c.linear_solver + "'");
  if (c.sparse_library == "suite_sparse")
    o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  else if (c.sparse_library == "eigen_sparse")
    o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  else
    throw InputError("graph config", InputError::field("solver.sparse_library"),
                     "expected suite_sparse or eigen_sparse, got '" + c.sparse_library + "'");
  return o;
}

/// Gaps between the times of absolute constraints (and the flight's ends).
void outage_warnings(const GraphState& st, const GraphInput& in, const std::vector<bool>& accepted, double limit_s,
                     std::vector<std::string>& warnings) {
  std::vector<double> t;
  for (const auto& r : in.refined)
    if (st.spline.contains(r.t)) t.push_back(r.t);
  for (std::size_t i = 0; i < in.gnss.size(); ++i)
    if (st.spline.contains(in.gnss[i].t) && (accepted.empty() || accepted[i])) t.push_back(in.gnss[i].t);
  if (t.empty()) return;
  std::sort(t.begin(), t.end());
  std::vector<double> edges{st.spline.t_min()};
  edges.insert(edges.end(), t.begin(), t.end());
  edges.push_back(st.spline.t_max());
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    if (edges[i + 1] - edges[i] > limit_s) {
      std::ostringstream s;
      s << "no absolute constraint (GNSS / refined) for " << edges[i + 1] - edges[i] << " s in [" << edges[i]
        << ", " << edges[i + 1] << "] s: the trajectory there follows odometry and IMU only";
      warnings.push_back(s.str());
    }
  }
}

}  // namespace

namespace {
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

GraphResult solve(const GraphInput& input, const GraphConfig& config, std::span<const double> stamps) {
  const Stopwatch watch;
  const double cpu0 = process_cpu_seconds();
  GraphResult res;
  GraphState state = initial_state(input, config);
  const double t_state = watch.seconds();
  const ceres::Solver::Options options = solver_options(config.solver);

  // [P] III-E anchor initialisation.
  const geometry::SE3d fallback = input.T_a_initial.value_or(geometry::SE3d());
  res.anchor_init = initialize_anchor(state.spline, input.refined, input.gnss, config, fallback);
  const double t_anchor = watch.seconds();
  state.set_T_a(res.anchor_init.T_a);
  res.georeferenced = res.anchor_init.source != AnchorSource::kNone;
  if (!res.georeferenced)
    res.warnings.push_back(
        "no GNSS fix and no refined pose inside the scans' time span: the anchor T_a stays at its initial "
        "value and the trajectory is not georeferenced");
  if (res.anchor_init.source == AnchorSource::kSingleFix)
    res.warnings.push_back("anchor yaw not observable from the absolute positions (one place only): kept the "
                           "initial yaw");

  GnssGate gate = gate_gnss(state.spline, state.T_a(), input.gnss, config.gnss.gate_m);
  spdlog::debug("graph: initial state {:.3f} s, anchor {:.3f} s, gate {:.3f} s", t_state, t_anchor - t_state,
                watch.seconds() - t_anchor);
  GraphProblem gp;
  for (int pass = 0;; ++pass) {
    const Stopwatch pass_watch;
    gp = build_problem(state, input, config, gate.accepted, !res.georeferenced);
    const double build_s = pass_watch.seconds();
    ceres::Solve(options, gp.problem.get(), &res.summary);
    ++res.solves;
    spdlog::debug("graph: pass {}: problem built in {:.3f} s, solved in {:.3f} s ({} iterations, cost {:.6g} -> {:.6g})",
                  pass, build_s, pass_watch.seconds() - build_s, res.summary.iterations.size(),
                  res.summary.initial_cost, res.summary.final_cost);
    if (spdlog::should_log(spdlog::level::trace)) {
      spdlog::trace("graph: pass {} Ceres report:\n{}", pass, res.summary.FullReport());
      for (const auto& it : res.summary.iterations)
        spdlog::trace("graph: pass {} iteration {}: cost {:.9g}, step {:.3g}, {}, {:.3f} s", pass, it.iteration,
                      it.cost, it.step_norm, it.step_is_successful ? "accepted" : "rejected",
                      it.iteration_time_in_seconds);
    }
    if (pass >= config.gnss.regate_iterations || input.gnss.empty() || config.gnss.gate_m <= 0.0) break;
    // Re-gate every fix against the optimised trajectory (recovers fixes the
    // initial prediction rejected because of odometry drift, and vice versa).
    GnssGate next = gate_gnss(state.spline, state.T_a(), input.gnss, config.gnss.gate_m);
    if (next.accepted == gate.accepted) break;
    gate = std::move(next);
  }
  evaluate_stats(gp);
  res.stats = gp.stats;
  res.gnss_rejected = gate.rejected;
  res.unconstrained_knots = gp.unconstrained_knots;
  res.warnings.insert(res.warnings.end(), gp.warnings.begin(), gp.warnings.end());
  outage_warnings(state, input, gate.accepted, config.outage_warning_s, res.warnings);
  if (gate.rejected > 0)
    res.warnings.push_back(std::to_string(gate.rejected) + " of " + std::to_string(input.gnss.size()) +
                           " raw GNSS fixes rejected by the gate (> " + std::to_string(config.gnss.gate_m) +
                           " m from the prediction)");
  if (!res.summary.IsSolutionUsable())
    res.warnings.push_back("Ceres did not return a usable solution: " + res.summary.message);

  // Outputs.
  res.T_a = state.T_a();
  res.spline = state.spline;
  for (std::size_t k = 0; k < state.biases.size(); ++k) {
    const auto& b = state.biases[k];
    res.biases.push_back({state.spline.t_min() + static_cast<double>(k) * state.bias_segment_s,
                          Eigen::Vector3d(b[0], b[1], b[2]), Eigen::Vector3d(b[3], b[4], b[5])});
  }
  std::vector<double> query;
  if (stamps.empty())
    for (const auto& s : input.scans) query.push_back(s.stamp);
  else
    query.assign(stamps.begin(), stamps.end());
  std::size_t clamped = 0;
  res.trajectory.reserve(query.size());
  for (double t : query) {
    if (!std::isfinite(t)) throw InputError(kSource, InputError::field("stamps"), "expected finite query stamps");
    const double tc = std::clamp(t, state.spline.t_min(), state.spline.t_max());
    if (tc != t) ++clamped;
    const geometry::SE3d T = state.pose_map(tc);
    if (!finite(T))
      throw std::runtime_error("graph: the optimised pose at t = " + std::to_string(t) +
                               " is not finite (solver: " + res.summary.message + ")");
    sensors::StampedPose p;
    p.t = t;
    p.p = T.t;
    p.q = T.q;
    res.trajectory.push_back(p);
  }
  if (clamped > 0)
    res.warnings.push_back(std::to_string(clamped) +
                           " requested stamps lie outside the scans' time span; their poses are clamped to it");
  for (const auto& w : res.warnings) spdlog::warn("graph: {}", w);
  res.seconds = watch.seconds();
  res.cpu_seconds = process_cpu_seconds() - cpu0;
  return res;
}

std::string stats_text(const GraphResult& r) {
  std::ostringstream s;
  for (std::size_t t = 0; t < kNumResidualTypes; ++t) {
    const ResidualStats& x = r.stats[t];
    if (x.count == 0 && x.rejected == 0 && x.outside == 0) continue;
    s << residual_type_name(static_cast<ResidualType>(t)) << ": " << x.count << " residuals, RMS "
      << x.rms_whitened << " sigma, max " << x.max_whitened << " sigma, rejected " << x.rejected << ", outside "
      << x.outside << "\n";
  }
  return s.str();
}

}  // namespace georeg::graph
