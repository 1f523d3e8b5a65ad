georeg_test(odometry
  SOURCES
    voxel_grid_test.cpp
    deskew_test.cpp
    gravity_test.cpp
    imu_prediction_test.cpp
    relative_covariance_test.cpp
    keyframe_map_test.cpp
    local_map_test.cpp
    lidar_odometry_test.cpp
    external_odometry_test.cpp
    drift_test.cpp
    run_odometry_test.cpp
  DEPS georeg::odometry)

# Drift on the simulated `ci` flight (simulates 40 s of 512-column LiDAR, then
# runs the whole odometry: ~30-45 s in release). Labelled "flight", not
# "unit": the release ctest preset runs it, the ASan preset (label "unit")
# leaves it out, where simulator + odometry would take several minutes.
if(TARGET georeg_odometry AND TARGET georeg_sim)
  add_executable(test_odometry_ci ci_scenario_test.cpp)
  target_compile_options(test_odometry_ci PRIVATE ${GEOREG_WARNINGS})
  target_include_directories(test_odometry_ci PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_odometry_ci PRIVATE
      GEOREG_SHARED_DATA_DIR="${GEOREG_SHARED_DATA_DIR}"
      GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GEOREG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(test_odometry_ci PRIVATE georeg::odometry georeg::sim GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_odometry_ci DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "flight;odometry_ci")
endif()
