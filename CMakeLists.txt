cmake_minimum_required(VERSION 3.13)
project(semantic_places)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic -Werror=uninitialized -Werror=maybe-uninitialized)

find_package(catkin REQUIRED COMPONENTS
  cv_bridge
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  image_geometry
  image_transport
  map_msgs
  message_generation
  nav_msgs
  nodelet
  pcl_conversions
  pluginlib
  rosbag
  roscpp
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2
  tf2_geometry_msgs
  tf2_msgs
  tf2_ros
  visualization_msgs
)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc ml)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED)

add_message_files(FILES
  DoorDetection.msg
  DoorDetections.msg
  LaserFeatures.msg
  ObjectDetection.msg
  ObjectDetections.msg
  PlaceClassification.msg
)
# Messages of the door detector (issue 6): add_message_files(FILES ...) here.
#   [doors messages]
# Messages of the semantic fusion (issue 8): add_message_files / add_service_files here.
#   [fusion messages]
# Services of the localizer (issue 5), if any.
#   [localization messages]
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS cv_bridge diagnostic_msgs diagnostic_updater geometry_msgs image_geometry image_transport map_msgs
    message_runtime nav_msgs nodelet pcl_conversions pluginlib rosbag roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs
    tf2 tf2_geometry_msgs tf2_msgs tf2_ros visualization_msgs
)

# ---------------------------------------------------------------------------------------------------------------------
# Core library: pure C++ (STL, Eigen, OpenCV, yaml-cpp, nlohmann-json). Never linked against catkin libraries, and
# linked with --no-undefined, so a stray ROS symbol fails the link (debian_ros_notes.md, section 4).
add_library(${PROJECT_NAME}_core SHARED
  src/core/adaboost.cpp
  src/core/atomic_file.cpp
  src/core/class_map.cpp
  src/core/decision_list.cpp
  src/core/evaluation.cpp
  src/core/hmm_filter.cpp
  src/core/labelled_map.cpp
  src/core/laser_features.cpp
  src/core/laser_scan.cpp
  src/core/number_format.cpp
  src/core/place_classifier.cpp
  src/core/place_model.cpp
  src/core/polygon_approximation.cpp
  src/core/run_simulator.cpp
  src/core/scan_sequence.cpp
  src/core/scan_simulator.cpp
  src/core/training.cpp
  src/core/world_config.cpp
  src/core/world_generator.cpp
  src/core/world_writer.cpp
)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_include_directories(${PROJECT_NAME}_core SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
# OpenCV types appear in public headers (cv::Mat grids), so its imported targets are linked PUBLIC.
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${OpenCV_LIBS} PRIVATE yaml-cpp nlohmann_json::nlohmann_json pthread)
set_target_properties(${PROJECT_NAME}_core PROPERTIES LINK_FLAGS "-Wl,--no-undefined")

# ---------------------------------------------------------------------------------------------------------------------
# ROS glue: conversions between ROS messages/bags and core types.
add_library(${PROJECT_NAME}_ros
  src/ros/bag_reader.cpp
)
target_include_directories(${PROJECT_NAME}_ros PUBLIC include)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)

# ---------------------------------------------------------------------------------------------------------------------
# Nodelets (src/nodelets, one class per file; lookup names in nodelet_plugins.xml) and the nodes that load the same
# classes in-process (src/nodes). --no-undefined: a missing symbol fails the link here, not the plugin load at run time.
add_library(${PROJECT_NAME}_nodelets
  src/nodelets/laser_features_nodelet.cpp
  src/nodelets/place_accuracy_nodelet.cpp
  src/nodelets/place_classifier_nodelet.cpp
)
target_include_directories(${PROJECT_NAME}_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(${PROJECT_NAME}_nodelets PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
set(SEMANTIC_PLACES_NODES laser_features_node place_accuracy_node place_classifier_node)
foreach(node ${SEMANTIC_PLACES_NODES})
  add_executable(${node} src/nodes/${node}.cpp)
  target_include_directories(${node} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${node} ${catkin_LIBRARIES})
  add_dependencies(${node} ${PROJECT_NAME}_nodelets)
endforeach()

# ---------------------------------------------------------------------------------------------------------------------
# Tools: `rosrun semantic_places <tool> --help`.
add_library(${PROJECT_NAME}_tool_common STATIC src/tools/tool_common.cpp)
# Where the tools find the package's config files: the source tree (devel space), then the install space.
target_compile_definitions(${PROJECT_NAME}_tool_common PRIVATE
  SEMANTIC_PLACES_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  SEMANTIC_PLACES_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/config"
)
set(SEMANTIC_PLACES_TOOLS evaluate generate_world simulate_run train)
foreach(tool ${SEMANTIC_PLACES_TOOLS})
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
    nlohmann_json::nlohmann_json)
endforeach()
# simulate_run writes ROS bags: it needs the generated message headers and the catkin include path (rosbag).
add_dependencies(simulate_run ${PROJECT_NAME}_generate_messages_cpp)
target_include_directories(simulate_run SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})

# Benchmarks (`make bench`): plain executables that print figures; not tests.
set(SEMANTIC_PLACES_BENCHMARKS bench_boosting bench_features bench_pipeline bench_simulator)
foreach(bench ${SEMANTIC_PLACES_BENCHMARKS})
  add_executable(${bench} src/bench/${bench}.cpp)
  target_link_libraries(${bench} ${PROJECT_NAME}_core pthread)
endforeach()

# =====================================================================================================================
# Semantic particle-filter localization (issue 5): ROS-free MRPT extension library, nodelet library, tools, tests.
# [localization begin]
# [localization end]

# =====================================================================================================================
# Kinect door detection (issue 6): ROS-free PCL detector library, nodelet library, tools, tests.
# [doors begin]
# [doors end]

# =====================================================================================================================
# Vision: object detectors and panoramic counts (issue 7): ROS-free library, nodelet library, tools, tests.
# [vision begin]
# [vision end]

# =====================================================================================================================
# Dempster-Shafer fusion and room segmentation (issue 8): ROS-free library, nodelet library, tools, tests.
# [fusion begin]
# [fusion end]

# ---------------------------------------------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS ${SEMANTIC_PLACES_BENCHMARKS} ${SEMANTIC_PLACES_TOOLS}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(TARGETS ${SEMANTIC_PLACES_NODES}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY config launch models rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
install(FILES nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# ---------------------------------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(GTest REQUIRED)
  set(SEMANTIC_PLACES_UNIT_TESTS
    test_adaboost
    test_class_map
    test_decision_list
    test_evaluation
    test_hmm_filter
    test_labelled_map
    test_laser_features
    test_laser_scan
    test_place_classifier
    test_place_model
    test_polygon_approximation
    test_run_simulator
    test_scan_sequence
    test_scan_simulator
    test_training
    test_world_generator
  )
  foreach(t ${SEMANTIC_PLACES_UNIT_TESTS})
    catkin_add_gtest(${t} test/unit/${t}.cpp)
    target_link_libraries(${t} ${PROJECT_NAME}_core yaml-cpp nlohmann_json::nlohmann_json GTest::gtest_main)
  endforeach()
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/bag_playback.test)
  # The nodelets on the shipped bag (rates, topics, online == offline) and on bad scans. Own main() (ros::init).
  add_rostest_gtest(test_place_accuracy test/rostest/place_classification.test test/ros/test_place_accuracy.cpp)
  target_include_directories(test_place_accuracy SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_place_accuracy ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(test_place_accuracy ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets)
  add_rostest(test/rostest/place_classification_4x.test DEPENDENCIES test_place_accuracy)
  # rviz with rviz/semantic_places.rviz under Xvfb on the bag: the place_markers colours are on the screenshot.
  add_rostest(test/rostest/rviz_markers.test DEPENDENCIES ${PROJECT_NAME}_nodelets)
  # launch/demo.launch (make demo): the PlaceAccuracy node's final report on the shipped bag.
  add_rostest(test/rostest/demo.test DEPENDENCIES ${PROJECT_NAME}_nodelets place_accuracy_node)
  add_rostest_gtest(test_bad_input test/rostest/bad_input.test test/ros/test_bad_input.cpp)
  target_include_directories(test_bad_input SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_bad_input ${catkin_LIBRARIES})
  add_dependencies(test_bad_input ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  roslaunch_add_file_check(test/rostest)
  catkin_add_gtest(test_bag_reader test/unit/test_bag_reader.cpp)
  target_include_directories(test_bag_reader SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_bag_reader ${PROJECT_NAME}_ros ${catkin_LIBRARIES} GTest::gtest_main)
  target_compile_definitions(test_bag_reader PRIVATE PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  # The tools as a user runs them: --help, exit codes, errors naming the file, no partial output.
  catkin_add_gtest(test_tools test/unit/test_tools.cpp)
  target_compile_definitions(test_tools PRIVATE TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}"
    PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_tools ${PROJECT_NAME}_core GTest::gtest_main)
  add_dependencies(test_tools ${SEMANTIC_PLACES_TOOLS})
  # Corrupt, truncated, wrong-version and absurdly large models, maps and scan files: exit 2, file named, no output
  # (issue 10); plus the core loaders' size limits. Same pattern as test_tools.
  catkin_add_gtest(test_file_robustness test/unit/test_file_robustness.cpp)
  target_compile_definitions(test_file_robustness PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}" PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_file_robustness ${PROJECT_NAME}_core GTest::gtest_main)
  add_dependencies(test_file_robustness ${SEMANTIC_PLACES_TOOLS})
  # The core loaders' limits and the fuzzing findings (fuzz/), as regression tests; also run by `make sanitize`.
  catkin_add_gtest(test_input_limits test/unit/test_input_limits.cpp)
  target_link_libraries(test_input_limits ${PROJECT_NAME}_core GTest::gtest_main)
endif()
