#pragma once
// TUM trajectory text files (Sturm et al. 2012): one pose per line,
//   t x y z qx qy qz qw
// t in seconds, position in the file's frame (world CRS for georeg outputs),
// rotation as a unit quaternion (child -> parent, i.e. the pose of the body).
//
// Reading: fields separated by spaces or tabs; lines starting with '#' and
// blank lines are skipped. Errors (InputError with the line number): a count
// of fields other than 8, a non-numeric or non-finite value, a quaternion
// whose norm differs from 1 by more than `max_quaternion_norm_error` (within
// it the quaternion is normalised), and a stamp not strictly greater than the
// previous one (time going backwards or a repeated stamp).
//
// Writing: t as "%.9f" when that reads back exactly (else the shortest exact
// fixed-point text), every other value in the shortest text that reads back
// bit-exactly, so world-CRS coordinates survive a round trip unchanged.
#include <iosfwd>
#include <string>

#include "georeg/sensors/measurements.h"

namespace georeg::io {

struct TumReadOptions {
  /// Largest accepted | |q| - 1 | before normalisation.
  double max_quaternion_norm_error = 1e-3;
};

sensors::Trajectory read_tum(const std::string& path, const TumReadOptions& options = {});
/// In-memory entry point (tests, fuzzing); `name` is used in error messages.
sensors::Trajectory read_tum(std::istream& in, const std::string& name, const TumReadOptions& options = {});

/// Writes the trajectory. std::invalid_argument for non-finite values or
/// stamps that do not increase strictly (what read_tum would refuse);
/// InputError when the file cannot be created.
void write_tum(const std::string& path, const sensors::Trajectory& trajectory);
void write_tum(std::ostream& out, const sensors::Trajectory& trajectory);

}  // namespace georeg::io
