georeg_test(pipeline SOURCES change_report_test.cpp coverage_test.cpp georeferenced_map_test.cpp DEPS georeg::pipeline)

# `georeg run`'s pipeline on the first 15 s of the simulated `ci` flight.
georeg_test(pipeline_ci FLIGHT
  SOURCES run_ci_test.cpp
  DEPS georeg::pipeline georeg::eval georeg::sim)
