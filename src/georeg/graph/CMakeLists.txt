# Continuous-time spline pose graph ([P] III-E; docs/architecture.md "graph").
# The core (pose_graph, residuals, anchor, gate, loops) needs only geometry and
# sensors; the stage runner (optimize, odometry_input, gnss_input) reads the
# earlier stages' files through io and geo.
georeg_module(graph
  SOURCES anchor_init.cpp gnss_gate.cpp gnss_input.cpp inputs.cpp loop_candidates.cpp odometry_input.cpp
          optimize.cpp pose_graph.cpp sqrt_information.cpp
  PUBLIC_DEPS georeg::common georeg::geometry georeg::sensors georeg::io georeg::geo Ceres::ceres
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
