#pragma once
// Multi-resolution surfel map (MARS, Quenzel & Behnke IROS'21; [P] III-A/III-C).
//
// One hashed voxel grid per level (cell sizes coarse → fine). Every cell keeps
// count, Σ(p − c) and Σ(p − c)(p − c)ᵀ in double, relative to the cell centre
// c, so that a map-frame coordinate of several km keeps sub-mm precision.
// finalize() turns cells with count ≥ min_points into surfels (mean,
// covariance, eigen-decomposition, regularised covariance for costs).
//
// Frame: whatever frame the points are added in (normally the map frame =
// world CRS minus a double origin, DESIGN.md §2). Units: metres.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace georeg::surfel {

/// Tunables of a surfel map.
struct SurfelMapConfig {
  /// Cell edge lengths, one level each, ordered coarse → fine.
  std::vector<double> cell_sizes_m{4.0, 2.0, 1.0, 0.5};
  /// A cell becomes a surfel once it holds at least this many points (≥ 3).
  int min_points = 10;
  /// Eigenvalue floor for the regularised covariance: λ ≥ (min_sigma_rel · cell)².
  double min_sigma_rel = 1e-2;
  /// Second floor relative to the largest eigenvalue: λ ≥ min_eigen_ratio · λ_max.
  double min_eigen_ratio = 1e-3;
};

template <class V>
void describe(V& v, SurfelMapConfig& c) {
  v.field("cell_sizes_m", c.cell_sizes_m,
          "surfel cell edge lengths [m], one level each, coarse to fine (MARS: 4/2/1 m)");
  v.field("min_points", c.min_points, "minimum points per cell for a valid surfel (>= 3)");
  v.field("min_sigma_rel", c.min_sigma_rel,
          "regularisation: eigenvalues clamped to >= (min_sigma_rel * cell)^2 (GICP-like plane "
          "regularisation)");
  v.field("min_eigen_ratio", c.min_eigen_ratio,
          "regularisation: eigenvalues clamped to >= min_eigen_ratio * largest eigenvalue");
}

/// Throws InputError (source "SurfelMapConfig", the offending field) when a value is unusable.
void validate(const SurfelMapConfig& c);

/// Statistics of the points of one cell.
struct Surfel {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();      ///< [m], frame of the map
  Eigen::Matrix3d cov_reg = Eigen::Matrix3d::Zero();   ///< cov with clamped eigenvalues, for costs
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();       ///< sample covariance (1/(n−1)) [m²]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< eigenvector of the smallest eigenvalue
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< ascending λ0 ≤ λ1 ≤ λ2 (of cov)
  double planarity = 0.0;                              ///< (λ1 − λ0) / λ2 ∈ [0, 1]
  std::uint32_t count = 0;                             ///< points in the cell
};

/// Which cells around a query point count as its neighbourhood.
enum class Neighbourhood {
  kCells27,  ///< the cell containing p and its 26 neighbours (MARS)
  kCells8,   ///< the 2×2×2 block of cells whose centres are nearest to p (trilinear-NDT style)
};
constexpr auto enum_entries(Neighbourhood) {
  return std::array{std::pair{Neighbourhood::kCells27, "cells27"},
                    std::pair{Neighbourhood::kCells8, "cells8"}};
}
inline constexpr std::size_t kMaxNeighbours = 27;

/// Integer cell coordinates of one level.
struct CellIndex {
  std::int32_t x = 0, y = 0, z = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

class SurfelMap {
 public:
  explicit SurfelMap(SurfelMapConfig config = {});

  /// Streams one point in. NaN/Inf points and points beyond the grid range
  /// (|coordinate| ≥ 2^20 cells) are skipped and counted in num_skipped().
  /// Throws std::logic_error on a read_only() map (all add overloads).
  void add(const Eigen::Vector3d& p_map);
  /// Adds a cloud given in its own frame: p_map = T_map_cloud · p (levels in parallel).
  void add(const std::vector<Eigen::Vector3f>& pts, const Eigen::Isometry3d& T_map_cloud);
  void add(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& T_map_cloud);

  /// Computes surfels of every cell changed since the last finalize(). Surfel
  /// indices already handed out stay valid (cells only ever gain points).
  void finalize();
  /// Forgets all points and surfels (config kept).
  void clear();

  const SurfelMapConfig& config() const { return config_; }
  std::size_t num_levels() const;
  double cell_size(std::size_t level) const;
  /// Valid surfels (count ≥ min_points) of a level as of the last finalize().
  const std::vector<Surfel>& surfels(std::size_t level) const;
  /// Cell of surfels(level)[i].
  CellIndex surfel_cell(std::size_t level, std::size_t i) const;
  /// Number of occupied cells (valid or not) of a level (of a read-only map:
  /// the cells with a surfel).
  std::size_t num_cells(std::size_t level) const;
  std::uint64_t num_points() const { return num_points_; }
  std::uint64_t num_skipped() const { return num_skipped_; }
  /// True when points were added after the last finalize().
  bool dirty() const;

  /// Cell containing p at a level.
  CellIndex cell_of(std::size_t level, const Eigen::Vector3d& p) const;
  /// Index into surfels(level) of the surfel of cell `c`, or −1 (no cell / not enough points).
  std::int64_t find(std::size_t level, const CellIndex& c) const;
  /// Indices into surfels(level) of the valid surfels in the cell containing p
  /// and its 26 neighbours (`out` is overwritten). Order: deterministic (by
  /// 4×4×4-cell index block, then x, y, z). Returns out.size().
  std::size_t neighbours(std::size_t level, const Eigen::Vector3d& p,
                         std::vector<std::uint32_t>& out) const;
  /// Allocation-free variant: writes at most kMaxNeighbours indices of the
  /// valid surfels of `nb` around p into out, returns how many.
  std::size_t neighbours(std::size_t level, const Eigen::Vector3d& p, Neighbourhood nb,
                         std::uint32_t* out) const;
  /// Calls f(index) for every valid surfel in the 3×3×3 block around p.
  template <class F>
  void for_each_neighbour(std::size_t level, const Eigen::Vector3d& p, F&& f) const {
    std::uint32_t idx[kMaxNeighbours];
    const std::size_t n = neighbours(level, p, Neighbourhood::kCells27, idx);
    for (std::size_t i = 0; i < n; ++i) f(idx[i]);
  }

  /// Binary serialisation (little-endian, versioned; exact round trip of
  /// config, surfels, their neighbour index and, with CellData::kKeep, the
  /// cell accumulators). A map written with CellData::kDrop (a model that is
  /// only registered against, never extended: `georeg model build`) loads as
  /// read-only: the same surfels and queries, but add() throws, and
  /// num_cells() counts the cells holding a surfel. deserialize() throws
  /// InputError naming `source` and the byte offset on truncated or
  /// inconsistent input; it reads `in` in blocks and seeks back to the byte
  /// after the map (`in` must be seekable: a file or string stream).
  enum class CellData { kKeep, kDrop };
  void serialize(std::ostream& out, CellData cells = CellData::kKeep) const;
  static SurfelMap deserialize(std::istream& in, const std::string& source = "<surfel stream>");
  /// True for a map loaded without its cell accumulators (see serialize()).
  bool read_only() const { return read_only_; }

  /// Approximate heap memory in bytes.
  std::size_t memory_bytes() const;

  struct Level;  // implementation detail (surfel_map.cpp)
  SurfelMap(const SurfelMap&);
  SurfelMap& operator=(const SurfelMap&);
  SurfelMap(SurfelMap&&) noexcept;
  SurfelMap& operator=(SurfelMap&&) noexcept;
  ~SurfelMap();

 private:
  SurfelMapConfig config_;
  std::vector<Level> levels_;
  std::uint64_t num_points_ = 0, num_skipped_ = 0;
  bool read_only_ = false;
};

/// Fills the derived fields of `s` (eigen-decomposition, normal, planarity,
/// regularised covariance) from s.mean/s.cov for a cell of size `cell_m`.
void compute_shape(Surfel& s, double cell_m, const SurfelMapConfig& config);

}  // namespace georeg::surfel
