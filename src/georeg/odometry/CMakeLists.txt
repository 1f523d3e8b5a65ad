# LiDAR-inertial odometry ([P] III-B; MARS): deskew, scan-to-keyframe-map
# registration, keyframes, local maps, external odometry, drift evaluation.
georeg_module(odometry
  SOURCES
    voxel_grid.cpp
    scan_preparation.cpp
    label_filter.cpp
    deskew.cpp
    gravity.cpp
    imu_prediction.cpp
    keyframe_map.cpp
    relative_covariance.cpp
    lidar_odometry.cpp
    local_map.cpp
    external_odometry.cpp
    run_odometry.cpp
    output.cpp
    drift.cpp
  PUBLIC_DEPS georeg::common georeg::geometry georeg::sensors georeg::surfel georeg::io TBB::tbb
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
