# The pipeline: wires the stages for `georeg run` (DESIGN.md §1); only the CLI uses it.
georeg_module(pipeline
  SOURCES change_report.cpp coverage.cpp georeferenced_map.cpp online.cpp run.cpp
  PUBLIC_DEPS georeg::common georeg::sensors georeg::io georeg::geo georeg::model georeg::filter georeg::odometry
              georeg::georef georeg::graph
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
