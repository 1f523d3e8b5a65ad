# ROS1 bags (issue 9) through Debian's librosbag-storage, without a ROS
# installation. Its pkg-config file is broken (it requires a pluginlib.pc that
# does not exist) and find_package(rosbag_storage) pulls in ament, so the
# headers and libraries are found one by one. Those headers need C++17 (their
# std::allocator<void>::rebind is gone in C++20): only ros_bag_file.cpp sees
# them, in a small C++17 object library of its own, behind the plain structs
# of ros_messages.h.
find_path(GEOREG_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_path(GEOREG_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/PointCloud2.h)
set(GEOREG_ROSBAG_LIBRARIES)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem)
  find_library(GEOREG_LIB_${lib} ${lib})
  if(NOT GEOREG_LIB_${lib})
    message(FATAL_ERROR "georeg: lib${lib} not found; run scripts/setup.sh (Debian packages librosbag-storage-dev "
                        "libsensor-msgs-dev libgeometry-msgs-dev)")
  endif()
  list(APPEND GEOREG_ROSBAG_LIBRARIES ${GEOREG_LIB_${lib}})
endforeach()
if(NOT GEOREG_ROSBAG_INCLUDE_DIR OR NOT GEOREG_SENSOR_MSGS_INCLUDE_DIR)
  message(FATAL_ERROR "georeg: rosbag/bag.h or sensor_msgs/PointCloud2.h not found; run scripts/setup.sh")
endif()

add_library(georeg_bag_ros OBJECT ros_bag_file.cpp)
set_target_properties(georeg_bag_ros PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON UNITY_BUILD OFF
                                                POSITION_INDEPENDENT_CODE ON)
target_compile_options(georeg_bag_ros PRIVATE ${GEOREG_WARNINGS})
target_include_directories(georeg_bag_ros PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(georeg_bag_ros SYSTEM PRIVATE
    ${GEOREG_ROSBAG_INCLUDE_DIR} /usr/include/pluginlib /usr/include/class_loader /usr/include/rcutils
    /usr/include/rcpputils /usr/include/ament_index_cpp)

georeg_module(bag
  SOURCES point_cloud2.cpp import_bag.cpp write_bag.cpp $<TARGET_OBJECTS:georeg_bag_ros>
  PUBLIC_DEPS georeg::common georeg::sensors georeg::io
  PRIVATE_DEPS georeg::geo ${GEOREG_ROSBAG_LIBRARIES})
