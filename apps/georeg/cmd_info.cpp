// `georeg info`: versions of georeg and of the libraries it was built with.
#include <Eigen/Core>
#include <ceres/version.h>
#include <gdal_version.h>
#include <proj.h>

#include <cstdio>

#include "commands.h"
#include "georeg/common/version.h"

namespace georeg::cli {

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "print georeg's version and the library versions it uses");
  cmd->callback([] {
    std::printf("georeg %s\n", kVersion);
    std::printf("Eigen %d.%d.%d\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
    std::printf("Ceres %s\n", CERES_VERSION_STRING);
    std::printf("GDAL %s\n", GDAL_RELEASE_NAME);
    const PJ_INFO info = proj_info();
    std::printf("PROJ %s\n", info.release);
  });
}

}  // namespace georeg::cli
