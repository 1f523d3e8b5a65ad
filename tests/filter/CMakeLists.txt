georeg_test(filter
  SOURCES
    voxel_features_test.cpp
    local_ground_test.cpp
    semantic_filter_test.cpp
    evaluation_test.cpp
    config_test.cpp
  DEPS georeg::filter georeg::io)
