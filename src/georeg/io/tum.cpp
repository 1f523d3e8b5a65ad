#include "georeg/io/tum.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "georeg/common/error.h"
#include "georeg/io/number_text.h"

namespace georeg::io {

sensors::Trajectory read_tum(std::istream& in, const std::string& name, const TumReadOptions& options) {
  static constexpr const char* kColumns[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  sensors::Trajectory out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::string_view s = line;
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    std::size_t i = s.find_first_not_of(" \t");
    if (i == std::string_view::npos || s[i] == '#') continue;
    double v[8];
    int k = 0;
    while (i != std::string_view::npos) {
      const std::size_t end = s.find_first_of(" \t", i);
      const std::string_view tok = s.substr(i, end == std::string_view::npos ? std::string_view::npos : end - i);
      if (k < 8) {
        if (!parse_double_text(tok, v[k]))
          throw InputError(name, InputError::line(n) + ", column '" + kColumns[k] + "'",
                           "expected a number, got '" + std::string(tok.substr(0, 40)) + "'");
        if (!std::isfinite(v[k]))
          throw InputError(name, InputError::line(n) + ", column '" + kColumns[k] + "'",
                           "expected a finite number, got '" + std::string(tok) + "'");
      }
      ++k;
      i = end == std::string_view::npos ? end : s.find_first_not_of(" \t", end);
    }
    if (k != 8)
      throw InputError(name, InputError::line(n),
                       "expected 8 fields (t x y z qx qy qz qw), got " + std::to_string(k));
    sensors::StampedPose p;
    p.t = v[0];
    p.p = Eigen::Vector3d(v[1], v[2], v[3]);
    p.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    const double norm = p.q.norm();
    if (!(std::abs(norm - 1.0) <= options.max_quaternion_norm_error))
      throw InputError(name, InputError::line(n),
                       "expected a unit quaternion (qx qy qz qw), got norm " + format_shortest(norm) +
                           " (tolerance " + format_shortest(options.max_quaternion_norm_error) + ")");
    if (std::abs(norm - 1.0) > 1e-12) p.q.normalize();  // exact unit quaternions stay bit-exact
    if (!out.empty() && !(p.t > out.back().t))
      throw InputError(name, InputError::line(n) + ", column 't'",
                       "stamp " + format_time(p.t) + (p.t == out.back().t ? " repeats" : " goes back in time from") +
                           " the previous stamp " + format_time(out.back().t) +
                           " (expected strictly increasing time)");
    out.push_back(p);
  }
  if (in.bad()) throw InputError(name, InputError::line(n + 1), "read error");
  return out;
}

sensors::Trajectory read_tum(const std::string& path, const TumReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the TUM trajectory (missing or unreadable)");
  return read_tum(in, path, options);
}

void write_tum(std::ostream& out, const sensors::Trajectory& trajectory) {
  std::string line;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const sensors::StampedPose& p = trajectory[i];
    if (!std::isfinite(p.t) || !p.p.allFinite() || !p.q.coeffs().allFinite())
      throw std::invalid_argument("write_tum: pose " + std::to_string(i) + " has a non-finite value");
    if (i > 0 && !(p.t > trajectory[i - 1].t))
      throw std::invalid_argument("write_tum: pose " + std::to_string(i) + " at t = " + format_time(p.t) +
                                  " does not come after t = " + format_time(trajectory[i - 1].t));
    line = format_time(p.t);
    for (double v : {p.p.x(), p.p.y(), p.p.z(), p.q.x(), p.q.y(), p.q.z(), p.q.w()}) {
      line += ' ';
      line += format_shortest(v);
    }
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
  }
}

void write_tum(const std::string& path, const sensors::Trajectory& trajectory) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "", "cannot create the TUM trajectory file");
  out << "# t x y z qx qy qz qw\n";
  write_tum(out, trajectory);
  out.close();
  if (!out) throw std::runtime_error("write_tum: writing " + path + " failed");
}

}  // namespace georeg::io
