// Text formats of the dataset folder: TUM trajectories and sensor CSVs. A one-
// hour flight has 720k IMU rows (200 Hz) and a 720k-pose truth trajectory.
#include <benchmark/benchmark.h>

#include <sstream>

#include "georeg/io/csv.h"
#include "georeg/io/tum.h"

namespace {

georeg::sensors::Trajectory make_trajectory(std::size_t n) {
  georeg::sensors::Trajectory tr(n);
  for (std::size_t i = 0; i < n; ++i) {
    tr[i].t = 1.7e9 + 0.005 * static_cast<double>(i);
    tr[i].p = Eigen::Vector3d(356000.0 + 0.01 * i, 5655000.0 - 0.003 * i, 90.0 + 1e-4 * i);
    tr[i].q = Eigen::Quaterniond(Eigen::AngleAxisd(1e-4 * i, Eigen::Vector3d::UnitZ()));
  }
  return tr;
}

void BM_TumWrite(benchmark::State& state) {
  const auto tr = make_trajectory(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    std::ostringstream out;
    georeg::io::write_tum(out, tr);
    benchmark::DoNotOptimize(out.str().size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_TumWrite)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_TumRead(benchmark::State& state) {
  std::ostringstream out;
  georeg::io::write_tum(out, make_trajectory(static_cast<std::size_t>(state.range(0))));
  const std::string text = out.str();
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(georeg::io::read_tum(in, "bench").size());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(text.size()));
}
BENCHMARK(BM_TumRead)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_CsvReadImu(benchmark::State& state) {
  std::ostringstream out;
  {
    georeg::io::CsvWriter w(out, {"t", "gx", "gy", "gz", "ax", "ay", "az"});
    for (long i = 0; i < state.range(0); ++i) {
      w.add_time(1.7e9 + 0.005 * i).add(1e-3 * i).add(-0.002).add(0.3 / (i + 1));
      w.add(0.1).add(0.2 * i).add(9.80665 + 1e-7 * i).end_row();
    }
  }
  const std::string text = out.str();
  for (auto _ : state) {
    std::istringstream in(text);
    georeg::io::CsvReader r(in, "imu.csv");
    double sum = 0;
    while (r.next())
      for (std::size_t c = 0; c < 7; ++c) sum += r.get_finite(c);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * static_cast<long>(text.size()));
}
BENCHMARK(BM_CsvReadImu)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
