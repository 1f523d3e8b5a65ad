#include "georeg/surfel/surfel_map.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <istream>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/huge_pages.h"

namespace georeg::surfel {
namespace {

constexpr std::int64_t kHalfRange = std::int64_t{1} << 20;  // cells per axis on each side
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
constexpr std::uint64_t kMask21 = (std::uint64_t{1} << 21) - 1;

std::uint64_t pack(const CellIndex& c) {
  return (static_cast<std::uint64_t>(c.x + kHalfRange) & kMask21) |
         ((static_cast<std::uint64_t>(c.y + kHalfRange) & kMask21) << 21) |
         ((static_cast<std::uint64_t>(c.z + kHalfRange) & kMask21) << 42);
}
CellIndex unpack(std::uint64_t k) {
  return {static_cast<std::int32_t>(static_cast<std::int64_t>(k & kMask21) - kHalfRange),
          static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 21) & kMask21) - kHalfRange),
          static_cast<std::int32_t>(static_cast<std::int64_t>((k >> 42) & kMask21) - kHalfRange)};
}
bool in_range(const CellIndex& c) {
  auto ok = [](std::int32_t v) { return v >= -kHalfRange && v < kHalfRange; };
  return ok(c.x) && ok(c.y) && ok(c.z);
}
std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

/// Per-cell accumulator, relative to the cell centre c: Σd, Σddᵀ (upper
/// triangle xx xy xz yy yz zz), d = p − c.
struct Accum {
  double s[3] = {0, 0, 0};
  double ss[6] = {0, 0, 0, 0, 0, 0};
  std::uint32_t n = 0;
  std::uint32_t dirty = 0;
};

struct SurfelMap::Level {
  double cell = 1.0, inv_cell = 1.0;
  // Open-addressing hash (linear probing): packed cell key → cell index.
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> vals;
  std::uint64_t mask = 0;
  // Cells (index = creation order).
  std::vector<Accum> acc;
  std::vector<std::uint64_t> cell_key;
  std::vector<std::int32_t> surfel_of_cell;
  std::vector<std::uint32_t> dirty_cells;
  // Surfels (index = order of becoming valid).
  std::vector<Surfel> surfels;
  std::vector<std::uint32_t> cell_of_surfel;
  // Neighbour index of the valid surfels: the grid is tiled into blocks of
  // 4×4×4 cells; an open-addressing hash maps a block to a dense array of 64
  // surfel indices (−1 = none). A 3×3×3 query touches ≤ 8 blocks (≈ 3.4 on
  // average) instead of 27 scattered hash slots.
  static constexpr int kBlockShift = 2, kBlockEdge = 1 << kBlockShift, kBlockMask = kBlockEdge - 1;
  using Block = std::array<std::int32_t, kBlockEdge * kBlockEdge * kBlockEdge>;
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t block = 0;
  };
  std::vector<Slot> bhash = std::vector<Slot>(16);
  std::vector<Block> blocks;

  static CellIndex block_of(const CellIndex& c) {
    return {c.x >> kBlockShift, c.y >> kBlockShift, c.z >> kBlockShift};  // floor division
  }
  static int local_index(const CellIndex& c) {
    return ((c.x & kBlockMask) * kBlockEdge + (c.y & kBlockMask)) * kBlockEdge + (c.z & kBlockMask);
  }
  std::int64_t block_find(std::uint64_t bkey) const {
    const std::uint64_t m = bhash.size() - 1;
    std::uint64_t h = mix(bkey) & m;
    while (true) {
      const Slot& s = bhash[h];
      if (s.key == bkey) return s.block;
      if (s.key == kEmpty) return -1;
      h = (h + 1) & m;
    }
  }
  void block_place(const Slot& s) {
    const std::uint64_t m = bhash.size() - 1;
    std::uint64_t h = mix(s.key) & m;
    while (bhash[h].key != kEmpty) h = (h + 1) & m;
    bhash[h] = s;
  }
  void index_insert(std::uint64_t key, std::uint32_t si) {
    const CellIndex c = unpack(key);
    const std::uint64_t bkey = pack(block_of(c));
    std::int64_t b = block_find(bkey);
    if (b < 0) {
      if (2 * (blocks.size() + 1) > bhash.size()) {
        std::vector<Slot> old(2 * bhash.size());
        old.swap(bhash);
        for (const Slot& s : old)
          if (s.key != kEmpty) block_place(s);
      }
      b = static_cast<std::int64_t>(blocks.size());
      Block fresh;
      fresh.fill(-1);
      blocks.push_back(fresh);
      block_place({bkey, static_cast<std::uint32_t>(b)});
    }
    blocks[static_cast<std::size_t>(b)][static_cast<std::size_t>(local_index(c))] =
        static_cast<std::int32_t>(si);
  }
  std::int64_t index_find(const CellIndex& c) const {
    if (!in_range(c)) return -1;
    const std::int64_t b = block_find(pack(block_of(c)));
    return b < 0 ? -1 : blocks[static_cast<std::size_t>(b)][static_cast<std::size_t>(local_index(c))];
  }
  // Valid surfels of the cells lo..hi (inclusive, per axis at most 2 blocks).
  std::size_t query_box(const CellIndex& lo, const CellIndex& hi, std::uint32_t* out) const {
    if (!in_range(lo) || !in_range(hi)) return 0;
    const CellIndex blo = block_of(lo), bhi = block_of(hi);
    std::size_t n = 0;
    for (std::int32_t bx = blo.x; bx <= bhi.x; ++bx)
      for (std::int32_t by = blo.y; by <= bhi.y; ++by)
        for (std::int32_t bz = blo.z; bz <= bhi.z; ++bz) {
          const std::int64_t b = block_find(pack(CellIndex{bx, by, bz}));
          if (b < 0) continue;
          const Block& blk = blocks[static_cast<std::size_t>(b)];
          const std::int32_t x0 = std::max(lo.x, bx << kBlockShift), x1 = std::min(hi.x, (bx << kBlockShift) + kBlockMask);
          const std::int32_t y0 = std::max(lo.y, by << kBlockShift), y1 = std::min(hi.y, (by << kBlockShift) + kBlockMask);
          const std::int32_t z0 = std::max(lo.z, bz << kBlockShift), z1 = std::min(hi.z, (bz << kBlockShift) + kBlockMask);
          for (std::int32_t x = x0; x <= x1; ++x)
            for (std::int32_t y = y0; y <= y1; ++y)
              for (std::int32_t z = z0; z <= z1; ++z) {
                const std::int32_t si = blk[static_cast<std::size_t>(local_index({x, y, z}))];
                if (si >= 0) out[n++] = static_cast<std::uint32_t>(si);
              }
        }
    return n;
  }

  explicit Level(double c = 1.0) : cell(c), inv_cell(1.0 / c) { rehash(64); }

  void rehash(std::size_t capacity) {
    keys.assign(capacity, kEmpty);
    vals.assign(capacity, 0);
    mask = capacity - 1;
    for (std::uint32_t i = 0; i < cell_key.size(); ++i) {
      std::uint64_t h = mix(cell_key[i]) & mask;
      while (keys[h] != kEmpty) h = (h + 1) & mask;
      keys[h] = cell_key[i];
      vals[h] = i;
    }
  }

  /// Room for n cells without regrowing (deserialisation knows the count).
  void reserve_cells(std::size_t n) {
    reserve_huge(cell_key, n);
    reserve_huge(acc, n);
    reserve_huge(surfel_of_cell, n);
    std::size_t capacity = keys.size();
    while (2 * (n + 1) > capacity) capacity *= 2;
    if (capacity != keys.size()) {
      reserve_huge(keys, capacity);
      reserve_huge(vals, capacity);
      rehash(capacity);
    }
  }

  std::int64_t lookup(std::uint64_t key) const {
    std::uint64_t h = mix(key) & mask;
    while (true) {
      const std::uint64_t k = keys[h];
      if (k == key) return vals[h];
      if (k == kEmpty) return -1;
      h = (h + 1) & mask;
    }
  }

  std::uint32_t insert_cell(std::uint64_t key) {
    if (2 * (cell_key.size() + 1) > keys.size()) rehash(2 * keys.size());
    std::uint64_t h = mix(key) & mask;
    while (keys[h] != kEmpty) {
      if (keys[h] == key) return vals[h];
      h = (h + 1) & mask;
    }
    const auto idx = static_cast<std::uint32_t>(cell_key.size());
    keys[h] = key;
    vals[h] = idx;
    cell_key.push_back(key);
    acc.emplace_back();
    surfel_of_cell.push_back(-1);
    return idx;
  }

  // Coordinates beyond the grid (or NaN) map to an out-of-range index, never
  // to an overflowing cast.
  static std::int32_t to_index(double v) {
    constexpr double kFar = static_cast<double>(std::int64_t{1} << 30);
    if (!(std::abs(v) < kFar)) return static_cast<std::int32_t>(kFar);
    return static_cast<std::int32_t>(std::floor(v));
  }
  CellIndex cell_of(const Eigen::Vector3d& p) const {
    return {to_index(p.x() * inv_cell), to_index(p.y() * inv_cell), to_index(p.z() * inv_cell)};
  }

  // p must be finite and inside the grid range (checked by the caller).
  void add(const Eigen::Vector3d& p) {
    const CellIndex c = cell_of(p);
    const std::uint32_t i = insert_cell(pack(c));
    Accum& a = acc[i];
    if (a.n == std::numeric_limits<std::uint32_t>::max()) return;  // saturated cell
    const double dx = p.x() - (c.x + 0.5) * cell;
    const double dy = p.y() - (c.y + 0.5) * cell;
    const double dz = p.z() - (c.z + 0.5) * cell;
    a.s[0] += dx;
    a.s[1] += dy;
    a.s[2] += dz;
    a.ss[0] += dx * dx;
    a.ss[1] += dx * dy;
    a.ss[2] += dx * dz;
    a.ss[3] += dy * dy;
    a.ss[4] += dy * dz;
    a.ss[5] += dz * dz;
    ++a.n;
    if (!a.dirty) {
      a.dirty = 1;
      dirty_cells.push_back(i);
    }
  }

  Surfel make_surfel(std::uint32_t ci, const SurfelMapConfig& cfg) const {
    const Accum& a = acc[ci];
    const CellIndex c = unpack(cell_key[ci]);
    const double n = a.n;
    const Eigen::Vector3d s(a.s[0], a.s[1], a.s[2]);
    Eigen::Matrix3d ss;
    ss << a.ss[0], a.ss[1], a.ss[2], a.ss[1], a.ss[3], a.ss[4], a.ss[2], a.ss[4], a.ss[5];
    Surfel out;
    out.count = a.n;
    out.mean = Eigen::Vector3d((c.x + 0.5) * cell, (c.y + 0.5) * cell, (c.z + 0.5) * cell) + s / n;
    // Sample covariance about the mean: (Σddᵀ − Σd Σdᵀ / n) / (n − 1).
    out.cov = (ss - s * s.transpose() / n) / (n - 1.0);
    compute_shape(out, cell, cfg);
    return out;
  }

  void finalize(const SurfelMapConfig& cfg) {
    const auto min_n = static_cast<std::uint32_t>(cfg.min_points);
    // Serial: hand out surfel indices in dirty order (deterministic).
    std::vector<std::uint32_t> todo;
    todo.reserve(dirty_cells.size());
    for (std::uint32_t ci : dirty_cells) {
      acc[ci].dirty = 0;
      if (acc[ci].n < min_n) continue;
      if (surfel_of_cell[ci] < 0) {
        const auto si = static_cast<std::uint32_t>(surfels.size());
        index_insert(cell_key[ci], si);
        surfel_of_cell[ci] = static_cast<std::int32_t>(si);
        surfels.emplace_back();
        cell_of_surfel.push_back(ci);
      }
      todo.push_back(ci);
    }
    dirty_cells.clear();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          const std::uint32_t ci = todo[k];
                          surfels[static_cast<std::size_t>(surfel_of_cell[ci])] = make_surfel(ci, cfg);
                        }
                      });
  }

  std::size_t memory_bytes() const {
    return keys.capacity() * sizeof(std::uint64_t) + vals.capacity() * sizeof(std::uint32_t) +
           acc.capacity() * sizeof(Accum) + cell_key.capacity() * sizeof(std::uint64_t) +
           surfel_of_cell.capacity() * sizeof(std::int32_t) +
           dirty_cells.capacity() * sizeof(std::uint32_t) + surfels.capacity() * sizeof(Surfel) +
           cell_of_surfel.capacity() * sizeof(std::uint32_t) + bhash.capacity() * sizeof(Slot) +
           blocks.capacity() * sizeof(Block);
  }
};

void validate(const SurfelMapConfig& c) {
  const std::string src = "SurfelMapConfig";
  if (c.cell_sizes_m.empty())
    throw InputError(src, InputError::field("cell_sizes_m"), "expected at least one cell size");
  for (std::size_t i = 0; i < c.cell_sizes_m.size(); ++i) {
    const double v = c.cell_sizes_m[i];
    if (!std::isfinite(v) || v <= 0.0)
      throw InputError(src, InputError::field("cell_sizes_m"),
                       "expected finite positive cell sizes, entry " + std::to_string(i) + " is " +
                           std::to_string(v));
  }
  if (c.min_points < 3)
    throw InputError(src, InputError::field("min_points"),
                     "expected >= 3 (a covariance needs 3 points), got " + std::to_string(c.min_points));
  if (!std::isfinite(c.min_sigma_rel) || c.min_sigma_rel <= 0.0)
    throw InputError(src, InputError::field("min_sigma_rel"), "expected a finite value > 0");
  if (!std::isfinite(c.min_eigen_ratio) || c.min_eigen_ratio < 0.0 || c.min_eigen_ratio >= 1.0)
    throw InputError(src, InputError::field("min_eigen_ratio"), "expected a value in [0, 1)");
}

void compute_shape(Surfel& s, double cell_m, const SurfelMapConfig& cfg) {
  s.cov = 0.5 * (s.cov + s.cov.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s.cov);
  Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(0.0);  // ascending
  const Eigen::Matrix3d V = es.eigenvectors();
  s.eigenvalues = lambda;
  s.normal = V.col(0).normalized();
  s.planarity = lambda(2) > 0.0 ? std::clamp((lambda(1) - lambda(0)) / lambda(2), 0.0, 1.0) : 0.0;
  // Regularised covariance: clamp eigenvalues to a floor (GICP-like), so that
  // rank-1/2 (line/plane) cells keep a finite weight in the costs.
  const double sigma_floor = cfg.min_sigma_rel * cell_m;
  const double floor_l = std::max(sigma_floor * sigma_floor, cfg.min_eigen_ratio * lambda(2));
  const Eigen::Vector3d lr = lambda.cwiseMax(floor_l);
  s.cov_reg = V * lr.asDiagonal() * V.transpose();
  s.cov_reg = 0.5 * (s.cov_reg + s.cov_reg.transpose()).eval();
}

SurfelMap::SurfelMap(SurfelMapConfig config) : config_(std::move(config)) {
  validate(config_);
  levels_.reserve(config_.cell_sizes_m.size());
  for (double c : config_.cell_sizes_m) levels_.emplace_back(c);
}
SurfelMap::SurfelMap(const SurfelMap&) = default;
SurfelMap& SurfelMap::operator=(const SurfelMap&) = default;
SurfelMap::SurfelMap(SurfelMap&&) noexcept = default;
SurfelMap& SurfelMap::operator=(SurfelMap&&) noexcept = default;
SurfelMap::~SurfelMap() = default;

namespace {
// Largest |coordinate| that keeps every level's cell index inside ±2^20.
double coordinate_limit(const SurfelMapConfig& c) {
  const double min_cell = *std::min_element(c.cell_sizes_m.begin(), c.cell_sizes_m.end());
  return (static_cast<double>(kHalfRange) - 1.0) * min_cell;
}
bool usable(const Eigen::Vector3d& p, double limit) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() < limit;
}
}  // namespace

namespace {
void require_writable(bool read_only) {
  if (read_only)
    throw std::logic_error("SurfelMap: this map was loaded without its cell accumulators (a model cache) and is "
                           "read-only; points cannot be added");
}
}  // namespace

void SurfelMap::add(const Eigen::Vector3d& p_map) {
  require_writable(read_only_);
  if (!usable(p_map, coordinate_limit(config_))) {
    ++num_skipped_;
    return;
  }
  for (Level& l : levels_) l.add(p_map);
  ++num_points_;
}

namespace {
template <class P>
std::vector<Eigen::Vector3d> transform_valid(const std::vector<P>& pts, const Eigen::Isometry3d& T,
                                             double limit, std::uint64_t& skipped) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(pts.size());
  for (const P& p : pts) {
    const Eigen::Vector3d q = T * p.template cast<double>();
    if (usable(q, limit))
      out.push_back(q);
    else
      ++skipped;
  }
  return out;
}
}  // namespace

void SurfelMap::add(const std::vector<Eigen::Vector3f>& pts, const Eigen::Isometry3d& T_map_cloud) {
  require_writable(read_only_);
  const auto q = transform_valid(pts, T_map_cloud, coordinate_limit(config_), num_skipped_);
  tbb::parallel_for(std::size_t{0}, levels_.size(), [&](std::size_t l) {
    for (const auto& p : q) levels_[l].add(p);
  });
  num_points_ += q.size();
}

void SurfelMap::add(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T_map_cloud) {
  require_writable(read_only_);
  const auto q = transform_valid(pts, T_map_cloud, coordinate_limit(config_), num_skipped_);
  tbb::parallel_for(std::size_t{0}, levels_.size(), [&](std::size_t l) {
    for (const auto& p : q) levels_[l].add(p);
  });
  num_points_ += q.size();
}

void SurfelMap::finalize() {
  for (Level& l : levels_) l.finalize(config_);
}

void SurfelMap::clear() {
  for (Level& l : levels_) l = Level(l.cell);
  num_points_ = num_skipped_ = 0;
  read_only_ = false;
}

std::size_t SurfelMap::num_levels() const { return levels_.size(); }
double SurfelMap::cell_size(std::size_t level) const { return levels_.at(level).cell; }
const std::vector<Surfel>& SurfelMap::surfels(std::size_t level) const {
  return levels_.at(level).surfels;
}
CellIndex SurfelMap::surfel_cell(std::size_t level, std::size_t i) const {
  const Level& l = levels_.at(level);
  return unpack(l.cell_key[l.cell_of_surfel.at(i)]);
}
std::size_t SurfelMap::num_cells(std::size_t level) const { return levels_.at(level).cell_key.size(); }
bool SurfelMap::dirty() const {
  return std::any_of(levels_.begin(), levels_.end(),
                     [](const Level& l) { return !l.dirty_cells.empty(); });
}
CellIndex SurfelMap::cell_of(std::size_t level, const Eigen::Vector3d& p) const {
  return levels_[level].cell_of(p);
}
std::int64_t SurfelMap::find(std::size_t level, const CellIndex& c) const {
  return levels_[level].index_find(c);
}
std::size_t SurfelMap::neighbours(std::size_t level, const Eigen::Vector3d& p, Neighbourhood nb,
                                  std::uint32_t* out) const {
  const Level& l = levels_[level];
  if (nb == Neighbourhood::kCells27) {
    const CellIndex c = l.cell_of(p);
    return l.query_box({c.x - 1, c.y - 1, c.z - 1}, {c.x + 1, c.y + 1, c.z + 1}, out);
  }
  // Lower corner of the 2×2×2 block of cells whose centres surround p.
  const CellIndex b = l.cell_of(p - Eigen::Vector3d::Constant(0.5 * l.cell));
  return l.query_box(b, {b.x + 1, b.y + 1, b.z + 1}, out);
}
std::size_t SurfelMap::neighbours(std::size_t level, const Eigen::Vector3d& p,
                                  std::vector<std::uint32_t>& out) const {
  out.resize(kMaxNeighbours);
  out.resize(neighbours(level, p, Neighbourhood::kCells27, out.data()));
  return out.size();
}

std::size_t SurfelMap::memory_bytes() const {
  std::size_t b = sizeof(*this) + levels_.capacity() * sizeof(Level);
  for (const Level& l : levels_) b += l.memory_bytes();
  return b;
}

// ---------------------------------------------------------------- serialisation
namespace {
static_assert(std::endian::native == std::endian::little, "serialisation assumes little-endian");
constexpr char kMagic[8] = {'G', 'R', 'S', 'U', 'R', 'F', 'E', 'L'};
// Version 2: a per-level flag says whether the cell accumulators follow; without
// them a surfel record names its cell by key instead of cell index.
constexpr std::uint32_t kVersion = 2;
// Record sizes: cell = key u64, count u32, dirty u8, Σd 3 f64, Σddᵀ 6 f64;
// surfel fields = mean 3, cov 9, cov_reg 9, normal 3, eigenvalues 3, planarity 1 (f64), count u32.
constexpr std::size_t kCellBytes = 8 + 4 + 1 + 9 * 8;
constexpr int kSurfelDoubles = 3 + 9 + 9 + 3 + 3 + 1;
constexpr std::size_t kSurfelFieldBytes = kSurfelDoubles * 8 + 4;
constexpr std::uint32_t kMaxLevels = 64;

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
void put_surfel(std::ostream& o, const Surfel& s) {
  o.write(reinterpret_cast<const char*>(s.mean.data()), 3 * sizeof(double));
  o.write(reinterpret_cast<const char*>(s.cov.data()), 9 * sizeof(double));
  o.write(reinterpret_cast<const char*>(s.cov_reg.data()), 9 * sizeof(double));
  o.write(reinterpret_cast<const char*>(s.normal.data()), 3 * sizeof(double));
  o.write(reinterpret_cast<const char*>(s.eigenvalues.data()), 3 * sizeof(double));
  put(o, s.planarity);
  put(o, s.count);
}

/// Reads the stream through a block buffer: a map holds millions of small
/// fields, and one istream::read per double cost seconds per km² of model.
/// The buffer reads ahead of the map's end; unread() seeks the stream back to
/// the first byte after the map, so what follows it (the model cache's height
/// map) can be read next. The stream must be seekable.
class Reader {
 public:
  Reader(std::istream& in, const std::string& source) : in_(in), source_(source) {}
  [[noreturn]] void fail(const std::string& what, std::uint64_t at) const {
    throw InputError(source_, InputError::byte(at), what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail(what, pos_); }
  void raw(void* dst, std::size_t n, const char* what) {
    char* out = static_cast<char*>(dst);
    while (n > 0) {
      if (head_ == buf_.size() && !refill())
        fail(std::string("truncated: expected ") + what + " (" + std::to_string(n) + " more bytes)");
      const std::size_t k = std::min(n, buf_.size() - head_);
      std::memcpy(out, buf_.data() + head_, k);
      head_ += k;
      out += k;
      n -= k;
      pos_ += k;
    }
  }
  template <class T>
  T get(const char* what) {
    T v;
    raw(&v, sizeof(T), what);
    return v;
  }
  /// The next n bytes as one contiguous block (n ≤ the block size), consumed.
  const char* view(std::size_t n, const char* what) {
    if (buf_.size() - head_ < n && !refill_keeping(n))
      fail(std::string("truncated: expected ") + what + " (" + std::to_string(n) + " bytes)");
    const char* p = buf_.data() + head_;
    head_ += n;
    pos_ += n;
    return p;
  }
  std::uint64_t pos() const { return pos_; }
  /// Gives the bytes read ahead into the buffer back to the stream.
  void unread() {
    const std::size_t ahead = buf_.size() - head_;
    if (ahead == 0) return;
    in_.clear();
    in_.seekg(-static_cast<std::streamoff>(ahead), std::ios::cur);
    buf_.clear();
    head_ = 0;
  }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  bool refill() {
    buf_.resize(kBlock);
    in_.read(buf_.data(), static_cast<std::streamsize>(kBlock));
    buf_.resize(static_cast<std::size_t>(in_.gcount()));
    head_ = 0;
    return !buf_.empty();
  }
  // Moves the unread bytes to the front and reads until at least n are buffered.
  bool refill_keeping(std::size_t n) {
    const std::size_t left = buf_.size() - head_;
    std::memmove(buf_.data(), buf_.data() + head_, left);
    buf_.resize(std::max(kBlock, n));
    in_.read(buf_.data() + left, static_cast<std::streamsize>(buf_.size() - left));
    buf_.resize(left + static_cast<std::size_t>(in_.gcount()));
    head_ = 0;
    return buf_.size() >= n;
  }
  std::istream& in_;
  const std::string& source_;
  std::vector<char> buf_;
  std::size_t head_ = 0;
  std::uint64_t pos_ = 0;
};
}  // namespace

void SurfelMap::serialize(std::ostream& o, CellData cells) const {
  // A read-only map has no accumulators left to write.
  const bool keep = cells == CellData::kKeep && !read_only_;
  o.write(kMagic, sizeof(kMagic));
  put(o, kVersion);
  put(o, static_cast<std::uint32_t>(levels_.size()));
  for (double c : config_.cell_sizes_m) put(o, c);
  put(o, static_cast<std::int32_t>(config_.min_points));
  put(o, config_.min_sigma_rel);
  put(o, config_.min_eigen_ratio);
  put(o, num_points_);
  put(o, num_skipped_);
  for (const Level& l : levels_) {
    put(o, static_cast<std::uint8_t>(keep ? 1 : 0));
    if (keep) {
      put(o, static_cast<std::uint64_t>(l.cell_key.size()));
      for (std::size_t i = 0; i < l.cell_key.size(); ++i) {
        const Accum& a = l.acc[i];
        put(o, l.cell_key[i]);
        put(o, a.n);
        put(o, static_cast<std::uint8_t>(a.dirty ? 1 : 0));
        o.write(reinterpret_cast<const char*>(a.s), sizeof(a.s));
        o.write(reinterpret_cast<const char*>(a.ss), sizeof(a.ss));
      }
    }
    put(o, static_cast<std::uint64_t>(l.surfels.size()));
    for (std::size_t i = 0; i < l.surfels.size(); ++i) {
      if (keep)
        put(o, l.cell_of_surfel[i]);
      else
        put(o, l.cell_key[l.cell_of_surfel[i]]);
      put_surfel(o, l.surfels[i]);
    }
  }
  if (!o) throw std::runtime_error("SurfelMap::serialize: write failed");
}

namespace {
template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
// Surfel fields from one record (layout of put_surfel); false when a double is not finite.
bool parse_surfel(const char* p, Surfel& s, int& bad_double) {
  double d[kSurfelDoubles];
  std::memcpy(d, p, sizeof(d));
  for (int k = 0; k < kSurfelDoubles; ++k)
    if (!std::isfinite(d[k])) {
      bad_double = k;
      return false;
    }
  std::memcpy(s.mean.data(), d, 3 * sizeof(double));
  std::memcpy(s.cov.data(), d + 3, 9 * sizeof(double));
  std::memcpy(s.cov_reg.data(), d + 12, 9 * sizeof(double));
  std::memcpy(s.normal.data(), d + 21, 3 * sizeof(double));
  std::memcpy(s.eigenvalues.data(), d + 24, 3 * sizeof(double));
  s.planarity = d[27];
  s.count = load<std::uint32_t>(p + kSurfelDoubles * sizeof(double));
  return true;
}
const char* surfel_field_name(int k) {
  if (k < 3) return "surfel mean";
  if (k < 12) return "surfel covariance";
  if (k < 21) return "surfel regularised covariance";
  if (k < 24) return "surfel normal";
  if (k < 27) return "surfel eigenvalues";
  return "surfel planarity";
}
}  // namespace

SurfelMap SurfelMap::deserialize(std::istream& in, const std::string& source) {
  // Bytes from here to the end of the stream (-1 when it cannot tell).
  std::int64_t stream_left = -1;
  if (const std::streampos here = in.tellg(); here != std::streampos(-1)) {
    in.seekg(0, std::ios::end);
    const std::streampos end = in.tellg();
    in.seekg(here);
    if (end != std::streampos(-1) && in) stream_left = static_cast<std::int64_t>(end - here);
    in.clear();
  }
  // A count the rest of the stream cannot hold is a corrupt file, not a reason to reserve gigabytes.
  auto check_count = [&](Reader& r, std::uint64_t n, std::size_t record_bytes, const char* what, std::uint64_t at) {
    if (n >= std::numeric_limits<std::uint32_t>::max()) r.fail(std::string("implausible ") + what + " count", at);
    if (stream_left >= 0 && n > static_cast<std::uint64_t>(stream_left) / record_bytes)
      r.fail("truncated: " + std::to_string(n) + " " + what + "s announced, the remaining " +
                 std::to_string(stream_left) + " bytes hold at most " +
                 std::to_string(static_cast<std::uint64_t>(stream_left) / record_bytes),
             at);
  };
  Reader r(in, source);
  char magic[8];
  r.raw(magic, sizeof(magic), "magic 'GRSURFEL'");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    r.fail("expected magic 'GRSURFEL' (not a georeg surfel map)", 0);
  const std::uint64_t at_version = r.pos();
  const auto version = r.get<std::uint32_t>("format version");
  if (version != kVersion)
    r.fail("expected format version " + std::to_string(kVersion) + ", got " + std::to_string(version),
           at_version);
  const std::uint64_t at_levels = r.pos();
  const auto nlev = r.get<std::uint32_t>("level count");
  if (nlev == 0 || nlev > kMaxLevels)
    r.fail("expected 1.." + std::to_string(kMaxLevels) + " levels, got " + std::to_string(nlev), at_levels);
  SurfelMapConfig cfg;
  cfg.cell_sizes_m.resize(nlev);
  const std::uint64_t at_cfg = r.pos();
  for (auto& c : cfg.cell_sizes_m) c = r.get<double>("cell size");
  cfg.min_points = r.get<std::int32_t>("min_points");
  cfg.min_sigma_rel = r.get<double>("min_sigma_rel");
  cfg.min_eigen_ratio = r.get<double>("min_eigen_ratio");
  try {
    validate(cfg);
  } catch (const InputError& e) {
    r.fail("invalid config: " + e.message() + " (" + e.where() + ")", at_cfg);
  }
  SurfelMap m(cfg);
  m.num_points_ = r.get<std::uint64_t>("point count");
  m.num_skipped_ = r.get<std::uint64_t>("skipped count");
  std::optional<bool> keep_all;
  for (Level& l : m.levels_) {
    const std::uint64_t at_flag = r.pos();
    const auto flag = r.get<std::uint8_t>("cell data flag");
    if (flag > 1) r.fail("expected cell data flag 0 or 1", at_flag);
    const bool keep = flag == 1;
    if (keep_all && *keep_all != keep) r.fail("cell data flag differs between levels", at_flag);
    keep_all = keep;
    std::uint64_t nc = 0;
    if (keep) {
      const std::uint64_t at_nc = r.pos();
      nc = r.get<std::uint64_t>("cell count");
      check_count(r, nc, kCellBytes, "cell", at_nc);
      l.reserve_cells(stream_left >= 0 ? nc : std::min<std::uint64_t>(nc, 1u << 20));
      for (std::uint64_t i = 0; i < nc; ++i) {
        const std::uint64_t at_cell = r.pos();
        const char* p = r.view(kCellBytes, "a cell record");
        const auto key = load<std::uint64_t>(p);
        if (key >> 63) r.fail("expected a cell key < 2^63", at_cell);
        const std::size_t before = l.cell_key.size();
        const std::uint32_t ci = l.insert_cell(key);
        if (l.cell_key.size() == before) r.fail("duplicate cell key", at_cell);
        Accum& a = l.acc[ci];
        a.n = load<std::uint32_t>(p + 8);
        const auto dirty = load<std::uint8_t>(p + 12);
        if (dirty > 1) r.fail("expected dirty flag 0 or 1", at_cell + 12);
        std::memcpy(a.s, p + 13, sizeof(a.s));
        std::memcpy(a.ss, p + 13 + sizeof(a.s), sizeof(a.ss));
        for (int k = 0; k < 9; ++k)
          if (!std::isfinite(k < 3 ? a.s[k] : a.ss[k - 3]))
            r.fail(k < 3 ? "expected a finite cell sum" : "expected a finite cell sum of squares", at_cell + 13 + 8 * k);
        if (dirty) {
          a.dirty = 1;
          l.dirty_cells.push_back(ci);
        }
      }
    }
    const std::uint64_t at_ns = r.pos();
    const auto ns = r.get<std::uint64_t>("surfel count");
    const std::size_t ref_bytes = keep ? 4 : 8;
    if (keep && ns > nc) r.fail("more surfels than cells", at_ns);
    check_count(r, ns, ref_bytes + kSurfelFieldBytes, "surfel", at_ns);
    reserve_huge(l.surfels, ns);
    reserve_huge(l.cell_of_surfel, ns);
    if (!keep) {
      reserve_huge(l.cell_key, ns);
      reserve_huge(l.surfel_of_cell, ns);
    }
    for (std::uint64_t i = 0; i < ns; ++i) {
      const std::uint64_t at_s = r.pos();
      const char* p = r.view(ref_bytes + kSurfelFieldBytes, "a surfel record");
      const auto si = static_cast<std::uint32_t>(l.surfels.size());
      std::uint32_t ci = 0;
      if (keep) {
        ci = load<std::uint32_t>(p);
        if (ci >= nc) r.fail("surfel cell index out of range", at_s);
        if (l.surfel_of_cell[ci] >= 0) r.fail("two surfels for one cell", at_s);
      } else {
        const auto key = load<std::uint64_t>(p);
        if (key >> 63) r.fail("expected a cell key < 2^63", at_s);
        if (l.index_find(unpack(key)) >= 0) r.fail("two surfels for one cell", at_s);
        ci = si;
        l.cell_key.push_back(key);
        l.surfel_of_cell.push_back(-1);
      }
      Surfel& s = l.surfels.emplace_back();
      int bad = 0;
      if (!parse_surfel(p + ref_bytes, s, bad))
        r.fail(std::string("expected a finite ") + surfel_field_name(bad), at_s + ref_bytes + 8 * bad);
      // A dirty cell may have gained points since its surfel was computed.
      const bool count_ok = !keep || (l.acc[ci].dirty ? s.count <= l.acc[ci].n : s.count == l.acc[ci].n);
      if (!count_ok || s.count < static_cast<std::uint32_t>(cfg.min_points))
        r.fail("surfel point count inconsistent with its cell", at_s);
      l.index_insert(l.cell_key[ci], si);
      l.surfel_of_cell[ci] = static_cast<std::int32_t>(si);
      l.cell_of_surfel.push_back(ci);
    }
    for (std::size_t ci = 0; keep && ci < l.acc.size(); ++ci)
      if (!l.acc[ci].dirty && l.acc[ci].n >= static_cast<std::uint32_t>(cfg.min_points) &&
          l.surfel_of_cell[ci] < 0)
        r.fail("finalized cell " + std::to_string(ci) + " has enough points but no surfel", at_ns);
  }
  m.read_only_ = keep_all.has_value() && !*keep_all;
  r.unread();
  return m;
}

}  // namespace georeg::surfel
