// Simulated airborne laser scanning of the true world, and a LAS 1.4 writer.
#include "georeg/sim/als_writer.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "georeg/model/raster_io.h"
#include "georeg/sim/sim_random.h"

namespace georeg::sim {
namespace {

constexpr int kMaxVegetationPasses = 4;     // a ray may pass this many leaf clumps before its last return
constexpr double kPassEpsilon = 0.05;       // restart behind a vegetation hit [m]
constexpr double kMinReturnSeparation = 1.0;  // ALS receivers separate returns at least this far apart [m]

std::uint16_t als_intensity(sensors::Label l) {
  // Reflectivity at 1064 nm: vegetation bright, asphalt dark.
  static constexpr double kRho[sensors::kNumLabels] = {0.3, 0.2, 0.35, 0.5, 0.3, 0.4, 0.35};
  return static_cast<std::uint16_t>(std::lround(kRho[static_cast<int>(l)] * 65535.0));
}

template <class T>
void put(std::string& buf, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  buf.append(b, sizeof(T));
}
void put_chars(std::string& buf, const std::string& s, std::size_t n) {
  std::string t = s.substr(0, n);
  t.resize(n, '\0');
  buf += t;
}

}  // namespace

std::uint8_t asprs_class(sensors::Label l) {
  switch (l) {
    case sensors::Label::kGround: return 2;
    case sensors::Label::kBuilding: return 6;
    case sensors::Label::kVegetation: return 5;
    default: return 1;
  }
}

AlsPoints simulate_als(const RayCaster& truth, const AlsConfig& cfg, std::uint64_t seed) {
  const World& w = truth.world();
  AlsPoints out;
  out.crs = w.crs;
  Eigen::AlignedBox2d area = w.bounds;
  area.min() += Eigen::Vector2d::Constant(cfg.margin_m);
  area.max() -= Eigen::Vector2d::Constant(cfg.margin_m);
  if (area.isEmpty()) return out;
  double zg = 0.0;
  for (float z : w.ground.z) zg += z;
  zg = w.ground.z.empty() ? 0.0 : zg / static_cast<double>(w.ground.z.size());
  const double z_air = zg + cfg.flying_height_m;
  const double half_swath = cfg.flying_height_m * std::tan(cfg.half_fov_deg * std::numbers::pi / 180.0);
  const double strip_step = 2.0 * half_swath * (1.0 - cfg.strip_overlap);
  const double s = 1.0 / std::sqrt(cfg.density_pts_m2);  // point spacing of one strip
  // Flight lines west-east; the first strip's swath starts at the area's south edge.
  std::vector<double> strips;
  for (double y = area.min().y() + half_swath; y - half_swath < area.max().y(); y += strip_step) strips.push_back(y);
  // One scan line = (strip, along-track position).
  const int n_along = static_cast<int>(std::ceil(area.sizes().x() / s));
  const int n_across = static_cast<int>(std::ceil(2.0 * half_swath / s));
  const std::size_t lines = strips.size() * static_cast<std::size_t>(n_along);
  std::vector<AlsPoints> per_line(lines);
  tbb::parallel_for(std::size_t{0}, lines, [&](std::size_t li) {
    const double yc = strips[li / static_cast<std::size_t>(n_along)];
    const double x = area.min().x() + (static_cast<double>(li % static_cast<std::size_t>(n_along)) + 0.5) * s;
    SplitMix r(substream(seed, li));
    std::vector<Eigen::Vector3f> org(static_cast<std::size_t>(n_across)), dir(static_cast<std::size_t>(n_across));
    std::vector<double> jitter_noise(static_cast<std::size_t>(n_across));
    const Eigen::Vector3d o(x, yc, z_air);
    for (int k = 0; k < n_across; ++k) {
      const double yt = yc - half_swath + (k + r.uniform()) * s;
      const double xt = x + (r.uniform() - 0.5) * s;
      org[static_cast<std::size_t>(k)] = o.cast<float>();
      dir[static_cast<std::size_t>(k)] = (Eigen::Vector3d(xt, yt, zg) - o).normalized().cast<float>();
      jitter_noise[static_cast<std::size_t>(k)] = r.normal(cfg.noise_sigma_m);
    }
    std::vector<RayCaster::Hit> hits(static_cast<std::size_t>(n_across));
    const float max_range = static_cast<float>(4.0 * cfg.flying_height_m);
    truth.cast(org.data(), dir.data(), hits.size(), max_range, hits.data());
    AlsPoints& P = per_line[li];
    for (std::size_t k = 0; k < hits.size(); ++k) {
      if (!hits[k].hit) continue;
      const Eigen::Vector3d d = dir[k].cast<double>();
      const Eigen::Vector3d p1 = o + (hits[k].range + jitter_noise[k]) * d;
      if (!area.contains(p1.head<2>())) continue;
      // Through vegetation: follow the ray to its last return.
      bool last = false;
      Eigen::Vector3d p2 = Eigen::Vector3d::Zero();
      sensors::Label l2 = hits[k].label;
      if (hits[k].label == sensors::Label::kVegetation && r.bernoulli(cfg.last_return_probability)) {
        double t = hits[k].range;
        for (int pass = 0; pass < kMaxVegetationPasses; ++pass) {
          const Eigen::Vector3f from = (o + (t + kPassEpsilon) * d).cast<float>();
          const RayCaster::Hit h = truth.cast(from, dir[k], max_range);
          if (!h.hit) break;
          t += kPassEpsilon + h.range;
          if (h.label != sensors::Label::kVegetation || pass + 1 == kMaxVegetationPasses) {
            l2 = h.label;
            p2 = o + (t + r.normal(cfg.noise_sigma_m)) * d;
            last = (t - hits[k].range) > kMinReturnSeparation;
            break;
          }
        }
      }
      const std::uint8_t n_ret = last ? 2 : 1;
      P.xyz.push_back(p1 + w.origin);
      P.classification.push_back(asprs_class(hits[k].label));
      P.intensity.push_back(als_intensity(hits[k].label));
      P.return_number.push_back(1);
      P.number_of_returns.push_back(n_ret);
      if (last) {
        P.xyz.push_back(p2 + w.origin);
        P.classification.push_back(asprs_class(l2));
        P.intensity.push_back(als_intensity(l2));
        P.return_number.push_back(2);
        P.number_of_returns.push_back(2);
      }
    }
  });
  for (const AlsPoints& P : per_line) {
    out.xyz.insert(out.xyz.end(), P.xyz.begin(), P.xyz.end());
    out.classification.insert(out.classification.end(), P.classification.begin(), P.classification.end());
    out.intensity.insert(out.intensity.end(), P.intensity.begin(), P.intensity.end());
    out.return_number.insert(out.return_number.end(), P.return_number.begin(), P.return_number.end());
    out.number_of_returns.insert(out.number_of_returns.end(), P.number_of_returns.begin(), P.number_of_returns.end());
  }
  return out;
}

void write_als_las(const std::string& path, const AlsPoints& pts) {
  const std::size_t n = pts.xyz.size();
  if (pts.classification.size() != n || pts.intensity.size() != n || pts.return_number.size() != n ||
      pts.number_of_returns.size() != n)
    throw std::invalid_argument("write_als_las: inconsistent point arrays for " + path);
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (n) {
    lo = hi = pts.xyz[0];
    for (const auto& p : pts.xyz) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double scale = 0.001;
  const Eigen::Vector3d offset(std::floor(lo.x()), std::floor(lo.y()), std::floor(lo.z()));
  const std::string wkt = pts.crs.empty() ? std::string() : model::crs_to_wkt(pts.crs, path);
  constexpr std::uint16_t kHeaderSize = 375;
  constexpr std::uint16_t kVlrHeader = 54;
  constexpr std::uint16_t kRecordLength = 30;  // point data record format 6
  const std::uint32_t n_vlr = wkt.empty() ? 0 : 1;
  const std::uint32_t point_offset = kHeaderSize + (n_vlr ? kVlrHeader + static_cast<std::uint32_t>(wkt.size() + 1) : 0);
  std::uint64_t by_return[15] = {};
  for (std::size_t i = 0; i < n; ++i) ++by_return[std::clamp<int>(pts.return_number[i], 1, 15) - 1];

  std::string h;
  h.reserve(point_offset);
  put_chars(h, "LASF", 4);
  put<std::uint16_t>(h, 0);                             // file source id
  put<std::uint16_t>(h, wkt.empty() ? 0 : 0x10);        // global encoding: WKT CRS
  put_chars(h, "", 16);                                 // GUID
  put<std::uint8_t>(h, 1);
  put<std::uint8_t>(h, 4);
  put_chars(h, "georeg simulator", 32);
  put_chars(h, "georeg sim::write_als_las", 32);
  put<std::uint16_t>(h, 0);  // creation day / year left 0: reproducible files
  put<std::uint16_t>(h, 0);
  put<std::uint16_t>(h, kHeaderSize);
  put<std::uint32_t>(h, point_offset);
  put<std::uint32_t>(h, n_vlr);
  put<std::uint8_t>(h, 6);
  put<std::uint16_t>(h, kRecordLength);
  put<std::uint32_t>(h, 0);  // legacy point count (0 for formats >= 6)
  for (int i = 0; i < 5; ++i) put<std::uint32_t>(h, 0);
  for (int i = 0; i < 3; ++i) put<double>(h, scale);
  for (int i = 0; i < 3; ++i) put<double>(h, offset[i]);
  put<double>(h, hi.x());
  put<double>(h, lo.x());
  put<double>(h, hi.y());
  put<double>(h, lo.y());
  put<double>(h, hi.z());
  put<double>(h, lo.z());
  put<std::uint64_t>(h, 0);  // waveform
  put<std::uint64_t>(h, 0);  // first EVLR
  put<std::uint32_t>(h, 0);  // EVLRs
  put<std::uint64_t>(h, n);
  for (std::uint64_t c : by_return) put<std::uint64_t>(h, c);
  if (n_vlr) {
    put<std::uint16_t>(h, 0);
    put_chars(h, "LASF_Projection", 16);
    put<std::uint16_t>(h, 2112);  // OGC coordinate system WKT
    put<std::uint16_t>(h, static_cast<std::uint16_t>(wkt.size() + 1));
    put_chars(h, "OGC WKT", 32);
    h += wkt;
    h.push_back('\0');
  }
  if (h.size() != point_offset) throw std::logic_error("write_als_las: header size mismatch");

  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write LAS file " + path);
  f.write(h.data(), static_cast<std::streamsize>(h.size()));
  std::string rec;
  rec.reserve(kRecordLength * 4096);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) put<std::int32_t>(rec, static_cast<std::int32_t>(std::llround((pts.xyz[i][k] - offset[k]) / scale)));
    put<std::uint16_t>(rec, pts.intensity[i]);
    put<std::uint8_t>(rec, static_cast<std::uint8_t>((pts.return_number[i] & 0x0f) | ((pts.number_of_returns[i] & 0x0f) << 4)));
    put<std::uint8_t>(rec, 0);  // classification flags, channel, scan direction, edge
    put<std::uint8_t>(rec, pts.classification[i]);
    put<std::uint8_t>(rec, 0);     // user data
    put<std::int16_t>(rec, 0);     // scan angle
    put<std::uint16_t>(rec, 0);    // point source id
    put<double>(rec, 0.0);         // GPS time
    if (rec.size() >= kRecordLength * 4000) {
      f.write(rec.data(), static_cast<std::streamsize>(rec.size()));
      rec.clear();
    }
  }
  f.write(rec.data(), static_cast<std::streamsize>(rec.size()));
  if (!f) throw std::runtime_error("error writing LAS file " + path);
}

}  // namespace georeg::sim
