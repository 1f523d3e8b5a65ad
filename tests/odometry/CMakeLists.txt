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
# runs the whole odometry: ~30-45 s in release).
georeg_test(odometry_ci FLIGHT
  SOURCES ci_scenario_test.cpp
  DEPS georeg::odometry georeg::sim)
