#include "georeg/io/refined_gnss.h"

#include <cmath>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/io/csv.h"
#include "georeg/io/number_text.h"

namespace georeg::io {
namespace {

constexpr double kMaxQuaternionNormError = 1e-3;

bool finite_pose(const RefinedGnssRow& r) {
  return r.p_world.allFinite() && r.q_world_body.coeffs().allFinite() &&
         std::abs(r.q_world_body.norm() - 1.0) <= kMaxQuaternionNormError;
}

void write_rows(CsvWriter& w, const std::vector<RefinedGnssRow>& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RefinedGnssRow& r = rows[i];
    if (!std::isfinite(r.t)) throw std::invalid_argument("write_refined_gnss: row " + std::to_string(i) + ": t is not finite");
    if (i > 0 && !(r.t > rows[i - 1].t))
      throw std::invalid_argument("write_refined_gnss: row " + std::to_string(i) + " at t = " + format_time(r.t) +
                                  " does not come after t = " + format_time(rows[i - 1].t));
    if (r.accepted && !finite_pose(r))
      throw std::invalid_argument("write_refined_gnss: accepted row " + std::to_string(i) +
                                  " has a non-finite position or a non-unit quaternion");
    if (r.n_hypotheses < 0 || !(r.search_ms >= 0.0))
      throw std::invalid_argument("write_refined_gnss: row " + std::to_string(i) +
                                  ": negative n_hypotheses or search_ms");
    w.add_time(r.t);
    w.add(r.p_world.x()).add(r.p_world.y()).add(r.p_world.z());
    w.add(r.q_world_body.x()).add(r.q_world_body.y()).add(r.q_world_body.z()).add(r.q_world_body.w());
    w.add_int(r.accepted ? 1 : 0);
    w.add(r.score).add(r.kappa_model).add(r.kappa_local);
    w.add_int(r.n_hypotheses);
    w.add(r.search_ms);
    std::string reason = r.reason;  // one line per row
    for (char& c : reason)
      if (c == '\n' || c == '\r') c = ' ';
    w.add(reason);
    w.end_row();
  }
  w.close();
}

std::vector<RefinedGnssRow> read_rows(CsvReader& in) {
  const std::vector<std::string>& names = refined_gnss_columns();
  std::vector<std::size_t> col(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) col[k] = in.column(names[k]);
  enum { T, X, Y, Z, QX, QY, QZ, QW, ACC, SCORE, KM, KL, NH, MS, REASON };
  std::vector<RefinedGnssRow> out;
  while (in.next()) {
    RefinedGnssRow r;
    r.t = in.get_finite(col[T]);
    if (!out.empty() && !(r.t > out.back().t))
      in.fail(col[T], "stamp " + format_time(r.t) + (r.t == out.back().t ? " repeats" : " goes back in time from") +
                          " the previous stamp " + format_time(out.back().t) + " (expected strictly increasing time)");
    r.p_world = {in.get_double(col[X]), in.get_double(col[Y]), in.get_double(col[Z])};
    r.q_world_body = Eigen::Quaterniond(in.get_double(col[QW]), in.get_double(col[QX]), in.get_double(col[QY]),
                                        in.get_double(col[QZ]));
    r.accepted = in.get_int(col[ACC], 0, 1) == 1;
    r.score = in.get_double(col[SCORE]);
    r.kappa_model = in.get_double(col[KM]);
    r.kappa_local = in.get_double(col[KL]);
    r.n_hypotheses = in.get_int(col[NH], 0, std::numeric_limits<int>::max());
    r.search_ms = in.get_double(col[MS]);
    if (!(r.search_ms >= 0.0) || std::isinf(r.search_ms))
      in.fail(col[MS], "expected a finite time >= 0 [ms], got '" + in.field(col[MS]) + "'");
    r.reason = in.field(col[REASON]);
    if (r.accepted) {
      for (int k : {X, Y, Z})
        if (!std::isfinite(r.p_world[k - X]))
          in.fail(col[k], "an accepted row needs a finite position, got '" + in.field(col[k]) + "'");
      const double norm = r.q_world_body.norm();
      if (!(std::abs(norm - 1.0) <= kMaxQuaternionNormError))
        in.fail(col[QW], "an accepted row needs a unit quaternion (qx qy qz qw), got norm " + format_shortest(norm));
      r.q_world_body.normalize();
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

const std::vector<std::string>& refined_gnss_columns() {
  static const std::vector<std::string> kColumns = {"t",     "x",           "y",           "z",
                                                    "qx",    "qy",          "qz",          "qw",
                                                    "accepted", "score",    "kappa_model", "kappa_local",
                                                    "n_hypotheses", "search_ms", "reason"};
  return kColumns;
}

void write_refined_gnss(const std::string& path, const std::vector<RefinedGnssRow>& rows) {
  CsvWriter w(path, refined_gnss_columns());
  write_rows(w, rows);
}

void write_refined_gnss(std::ostream& out, const std::vector<RefinedGnssRow>& rows) {
  CsvWriter w(out, refined_gnss_columns());
  write_rows(w, rows);
}

std::vector<RefinedGnssRow> read_refined_gnss(const std::string& path) {
  CsvReader in(path);
  return read_rows(in);
}

std::vector<RefinedGnssRow> read_refined_gnss(std::istream& in, const std::string& name) {
  CsvReader reader(in, name);
  return read_rows(reader);
}

}  // namespace georeg::io
