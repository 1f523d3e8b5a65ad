# Evaluation against ground truth ([P] Table I, DESIGN.md §6): trajectory
# errors, Table I of a result folder, Markdown and JSON.
georeg_module(eval
  SOURCES trajectory_error.cpp table_one.cpp
  PUBLIC_DEPS georeg::common georeg::sensors georeg::io georeg::odometry
  PRIVATE_DEPS georeg::graph nlohmann_json::nlohmann_json)
