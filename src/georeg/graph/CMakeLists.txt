# Continuous-time spline pose graph ([P] III-E; docs/architecture.md "graph").
georeg_module(graph
  SOURCES anchor_init.cpp gnss_gate.cpp inputs.cpp loop_candidates.cpp pose_graph.cpp sqrt_information.cpp
  PUBLIC_DEPS georeg::common georeg::geometry georeg::sensors Ceres::ceres)
