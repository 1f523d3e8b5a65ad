// Pose graph solve time on synthetic flights of growing length ([P] IV: the
// optimiser takes ~1.5 s for a 166 s sequence; targets 166 s <= 0.5 s, 1 h <= 15 s,
// <= 2 GB). Scans at 10 Hz (odometry d_o to keyframes every 5 scans, IMU
// e_Delta between consecutive scans), raw GNSS at 5 Hz (the simulator's rate),
// a refined pose every 10 s, a relative constraint every 10 s; knots every 0.1 s.
// Counters: rss_peak_MB (process peak, so run one length per invocation with
// --benchmark_filter), rmse_m against the truth, ceres_iters, scans.
// GEOREG_LOG=debug prints the time of each solver pass (trace: every iteration and
// Ceres' report); GEOREG_SPARSE=suite_sparse|eigen_sparse picks the sparse library.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>

#include "georeg/common/log.h"
#include "georeg/graph/pose_graph.h"
#include "graph/synthetic_flight.h"

namespace {

using namespace georeg::graph;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_GraphSolve(benchmark::State& state) {
  if (const char* level = std::getenv("GEOREG_LOG")) georeg::set_log_level(level);
  testing::FlightOptions o;
  o.duration_s = static_cast<double>(state.range(0));
  o.gnss_rate_hz = 5.0;
  o.refined_period_s = 10.0;
  o.relative_period_s = 10.0;
  const testing::Flight f = testing::make_flight(o);
  GraphConfig c;
  c.solver.threads = 2;
  if (const char* lib = std::getenv("GEOREG_SPARSE")) c.solver.sparse_library = lib;
  GraphResult r;
  for (auto _ : state) {
    r = solve(f.input, c);
    benchmark::DoNotOptimize(r.trajectory.data());
  }
  state.counters["rmse_m"] = testing::position_rmse(f.truth, r.trajectory);
  state.counters["ceres_iters"] = static_cast<double>(r.summary.iterations.size());
  state.counters["scans"] = static_cast<double>(f.input.scans.size());
  state.counters["rss_peak_MB"] = peak_rss_mb();
  state.counters["solves"] = r.solves;
  state.counters["jac_s"] = r.summary.jacobian_evaluation_time_in_seconds;
  state.counters["linsolve_s"] = r.summary.linear_solver_time_in_seconds;
  state.counters["ceres_s"] = r.summary.total_time_in_seconds;
  state.counters["solve_cpu_s"] = r.cpu_seconds;
}
BENCHMARK(BM_GraphSolve)->Arg(166)->Arg(600)->Arg(1800)->Arg(3600)->Unit(benchmark::kMillisecond)->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
