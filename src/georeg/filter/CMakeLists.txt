# Scan filter ([P] III-B): keep ground + building points, by label or by a
# geometric classifier (voxel planarity and normals, local ground, segments).
georeg_module(filter
  SOURCES
    voxel_hash.cpp
    voxel_features.cpp
    local_ground.cpp
    segments.cpp
    geometric_classifier.cpp
    semantic_filter.cpp
    evaluation.cpp
  PUBLIC_DEPS georeg::common georeg::sensors TBB::tbb)
