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
  dynamic_reconfigure
  geometry_msgs
  image_geometry
  image_transport
  map_msgs
  message_filters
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
add_message_files(FILES SemanticGrid.msg)
add_service_files(FILES GetPlace.srv LoadMap.srv SaveMap.srv)
# Services of the localizer (issue 5), if any.
#   [localization messages]
generate_messages(DEPENDENCIES geometry_msgs sensor_msgs std_msgs)
# Live-tunable parameters (cfg/*.cfg -> <pkg>/<Name>Config.h); before catkin_package().
generate_dynamic_reconfigure_options(cfg/PlaceClassifier.cfg cfg/DoorDetectorReconfigure.cfg
  cfg/SemanticFusion.cfg cfg/SemanticLocalization.cfg)

# Test frameworks, found once for every area's tests below (gtest, rostest, roslaunch file checks).
if(CATKIN_ENABLE_TESTING)
  find_package(GTest REQUIRED)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs image_geometry
    image_transport map_msgs message_filters message_runtime nav_msgs nodelet pcl_conversions pluginlib rosbag roscpp
    rosgraph_msgs sensor_msgs std_msgs std_srvs tf2 tf2_geometry_msgs tf2_msgs tf2_ros visualization_msgs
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
add_dependencies(${PROJECT_NAME}_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)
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
# Replaying any bag offline into a report (issue 9 item 3): the replay_report tool and its tests.
# [replay begin]
add_executable(replay_report src/tools/replay_localization.cpp src/tools/replay_report.cpp)
# Where the tool finds the default models (laser_180 / laser_360): the source tree (devel space), then the install space.
target_compile_definitions(replay_report PRIVATE SEMANTIC_PLACES_SOURCE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  SEMANTIC_PLACES_INSTALL_MODELS_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}/models")
target_include_directories(replay_report SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
# The localizer pass (replay_localization.cpp) links the MRPT-based localization library, the semantic map the
# fusion library.
target_link_libraries(replay_report ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_localization ${PROJECT_NAME}_fusion
  ${PROJECT_NAME}_segmentation ${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
add_dependencies(replay_report ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS replay_report
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  # The tool as a user runs it: --help, exit 2 on a missing bag, a report on test/data/sim_run.bag, the real bags.
  catkin_add_gtest(test_replay_report test/unit/test_replay_report.cpp)
  target_compile_definitions(test_replay_report PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}" PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_replay_report nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(test_replay_report replay_report)
  # launch/replay.launch with a map: the classifier and the localizer publish on the shipped bag.
  add_rostest(test/rostest/replay.test DEPENDENCIES ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_localization_nodelets)
endif()
# [replay end]

# =====================================================================================================================
# Semantic particle-filter localization (issue 5): ROS-free MRPT extension library, nodelet library, tools, tests.
# [localization begin]
find_package(mrpt-slam REQUIRED)
find_package(mrpt-maps REQUIRED)
# ROS-free: MRPT extension (semantic grid map, place observation) and the SemanticLocalizer facade. A shared library
# so the MRPT map registration (a static initialiser) is never dropped by the linker (mrpt_extension.md, section 7).
add_library(${PROJECT_NAME}_localization SHARED
  src/core/observation_place_class.cpp
  src/core/semantic_grid_map.cpp
  src/core/semantic_localizer.cpp
)
target_include_directories(${PROJECT_NAME}_localization PUBLIC include)
# MRPT types appear in the public MRPT-extension headers (semantic_grid_map.h), so MRPT is linked PUBLIC.
target_link_libraries(${PROJECT_NAME}_localization PUBLIC ${PROJECT_NAME}_core mrpt::slam mrpt::maps)
set_target_properties(${PROJECT_NAME}_localization PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
install(TARGETS ${PROJECT_NAME}_localization
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# Tool and benchmark (they link only the ROS-free libraries).
add_executable(localization_experiment src/tools/localization_experiment.cpp)
target_link_libraries(localization_experiment ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_localization
  ${PROJECT_NAME}_pose_clusters ${PROJECT_NAME}_core nlohmann_json::nlohmann_json)
add_executable(bench_localization src/bench/bench_localization.cpp)
target_link_libraries(bench_localization ${PROJECT_NAME}_localization ${PROJECT_NAME}_core)
install(TARGETS bench_localization localization_experiment
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_semantic_localization test/unit/test_semantic_localization.cpp)
  target_link_libraries(test_semantic_localization ${PROJECT_NAME}_localization GTest::gtest_main)
  catkin_add_gtest(test_localization_tools test/unit/test_localization_tools.cpp)
  target_compile_definitions(test_localization_tools PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}" PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_localization_tools nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(test_localization_tools localization_experiment bench_localization generate_world simulate_run)
endif()
# -- localization nodelet (loc-ros)
# ROS-free: amcl-style clusters of the particle set (the pose the nodelet reports), own small shared library.
add_library(${PROJECT_NAME}_pose_clusters SHARED
  src/core/pose_clusters.cpp
)
target_include_directories(${PROJECT_NAME}_pose_clusters PUBLIC include)
set_target_properties(${PROJECT_NAME}_pose_clusters PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
# semantic_places/SemanticLocalization (amcl-compatible ROS interface over the SemanticLocalizer facade) in its own
# nodelet library, so a manager that loads only the classifier never loads MRPT; and the node of the same class.
add_library(${PROJECT_NAME}_localization_nodelets
  src/nodelets/semantic_localization_nodelet.cpp
)
target_include_directories(${PROJECT_NAME}_localization_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_localization ${PROJECT_NAME}_pose_clusters
  ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_localization_nodelets ${catkin_EXPORTED_TARGETS}
  ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
set_target_properties(${PROJECT_NAME}_localization_nodelets PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
add_executable(semantic_localization_node src/nodes/semantic_localization_node.cpp)
target_include_directories(semantic_localization_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(semantic_localization_node ${catkin_LIBRARIES})
add_dependencies(semantic_localization_node ${PROJECT_NAME}_localization_nodelets)
install(TARGETS ${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_pose_clusters
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS semantic_localization_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_pose_clusters test/unit/test_pose_clusters.cpp)
  target_link_libraries(test_pose_clusters ${PROJECT_NAME}_pose_clusters GTest::gtest_main)
  # Classifier + localizer on the shipped bag test/data/sim_run.bag in its building (test/data/sim_world: written by
  # `generate_world --seed 1`, the world of dev/make_test_data.sh): tracking from the initial pose, and global
  # localization after the global_localization service call; both check the final map -> base_link against the
  # bag's ground truth. The tester is one gtest node with parameters.
  add_rostest_gtest(test_localization test/rostest/localization_tracking.test test/ros/test_localization.cpp)
  target_include_directories(test_localization SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_localization ${catkin_LIBRARIES})
  add_dependencies(test_localization ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_localization_nodelets
    ${PROJECT_NAME}_nodelets)
  add_rostest(test/rostest/localization_global.test DEPENDENCIES test_localization)
  # Mode semantic through the nodelet's default lean step (semantic_fast_path).
  add_rostest(test/rostest/localization_semantic_tracking.test DEPENDENCIES test_localization)
  # The node: amcl_pose, particlecloud and map with good parameters, a fatal stop (no amcl_pose) on a bad one.
  add_rostest(test/rostest/localization_interface.test DEPENDENCIES semantic_localization_node test_localization)
  # rviz with rviz/localization.rviz under Xvfb: the particle cloud is on the screenshot.
  add_rostest(test/rostest/rviz_localization.test DEPENDENCIES ${PROJECT_NAME}_localization_nodelets
    ${PROJECT_NAME}_nodelets)
endif()
# [localization end]

# =====================================================================================================================
# Kinect door detection (issue 6): ROS-free PCL detector library, nodelet library, tools, tests.
# [doors begin]
# ROS-free detector library (OpenCV, Eigen; it reads clouds through a zero-copy CloudView, so it needs no PCL).
add_library(${PROJECT_NAME}_doors SHARED
  src/core/door_detector.cpp
  src/core/door_evaluation.cpp
  src/core/door_scene.cpp
)
target_include_directories(${PROJECT_NAME}_doors PUBLIC include)
target_link_libraries(${PROJECT_NAME}_doors PUBLIC ${OpenCV_LIBS} Eigen3::Eigen PRIVATE yaml-cpp)
set_target_properties(${PROJECT_NAME}_doors PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
# Tools: detect_doors (bag or PCD; PCL only for reading PCD files) and evaluate_doors (generated world + its run).
find_package(PCL 1.13 REQUIRED COMPONENTS common io)
set(SEMANTIC_PLACES_DOOR_TOOLS detect_doors evaluate_doors)
foreach(tool ${SEMANTIC_PLACES_DOOR_TOOLS})
  add_executable(${tool} src/tools/${tool}.cpp)
  target_include_directories(${tool} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${tool} ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_doors ${PROJECT_NAME}_core ${catkin_LIBRARIES}
    nlohmann_json::nlohmann_json)
  add_dependencies(${tool} ${PROJECT_NAME}_generate_messages_cpp)
endforeach()
target_include_directories(detect_doors SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(detect_doors ${PCL_LIBRARIES})
# The DoorDetector nodelet in its own library (no MRPT: it loads into a camera driver's manager) and its node.
add_library(${PROJECT_NAME}_door_nodelets src/nodelets/door_detector_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_door_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_doors ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_door_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)
set_target_properties(${PROJECT_NAME}_door_nodelets PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
add_executable(door_detector_node src/nodes/door_detector_node.cpp)
target_include_directories(door_detector_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(door_detector_node ${catkin_LIBRARIES})
add_dependencies(door_detector_node ${PROJECT_NAME}_door_nodelets)
install(TARGETS ${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_doors
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# Benchmark: ms per organized cloud (640 x 480 and 320 x 240 synthetic Kinect frames).
add_executable(bench_doors src/bench/bench_doors.cpp)
target_link_libraries(bench_doors ${PROJECT_NAME}_doors ${PROJECT_NAME}_core)
install(TARGETS bench_doors detect_doors door_detector_node evaluate_doors
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  # The real RGB-D frame of mrpt-common is read with MRPT in the test only.
  find_package(mrpt-obs REQUIRED)
  catkin_add_gtest(test_door_detector test/unit/test_door_detector.cpp)
  target_link_libraries(test_door_detector ${PROJECT_NAME}_doors mrpt::obs GTest::gtest_main)
  catkin_add_gtest(test_door_evaluation test/unit/test_door_evaluation.cpp)
  target_link_libraries(test_door_evaluation ${PROJECT_NAME}_doors GTest::gtest_main)
  catkin_add_gtest(test_door_tools test/unit/test_door_tools.cpp)
  target_compile_definitions(test_door_tools PRIVATE TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  target_link_libraries(test_door_tools ${PROJECT_NAME}_doors nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(test_door_tools detect_doors evaluate_doors)
  # The nodelet on a 30 s simulated Kinect run, generated at build time by the package's own tools (55 MB: not
  # committed) with recessed closed leaves.
  set(DOOR_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/door_test)
  add_custom_command(OUTPUT ${DOOR_TEST_DIR}/run.bag
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DOOR_TEST_DIR}
    COMMAND $<TARGET_FILE:generate_world> --seed 44 --out ${DOOR_TEST_DIR}/world
    COMMAND $<TARGET_FILE:simulate_run> --world ${DOOR_TEST_DIR}/world --out ${DOOR_TEST_DIR}/run.bag --duration 30
      --kinect --seed 44 --closed-leaf-centred --quiet
    DEPENDS generate_world simulate_run
    COMMENT "Simulating the door detector's test run"
  )
  add_custom_target(${PROJECT_NAME}_door_test_bag DEPENDS ${DOOR_TEST_DIR}/run.bag)
  add_rostest_gtest(test_door_detector_ros test/rostest/door_detection.test test/ros/test_door_detector.cpp)
  target_compile_definitions(test_door_detector_ros PRIVATE DOOR_TEST_BAG="${DOOR_TEST_DIR}/run.bag")
  target_include_directories(test_door_detector_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_door_detector_ros ${PROJECT_NAME}_doors ${catkin_LIBRARIES})
  add_dependencies(test_door_detector_ros ${PROJECT_NAME}_door_test_bag ${PROJECT_NAME}_door_nodelets
    ${PROJECT_NAME}_generate_messages_cpp)
endif()
# [doors end]

# =====================================================================================================================
# Vision: object detectors and panoramic counts (issue 7): ROS-free library, nodelet library, tools, tests.
# [vision begin]
# OpenCV's imported module targets (objdetect, dnn, videoio) exist after the find_package(OpenCV) above; check them
# here rather than calling find_package(OpenCV) again, which would replace OpenCV_LIBS for the other areas.
foreach(sp_vision_module opencv_objdetect opencv_dnn opencv_videoio)
  if(NOT TARGET ${sp_vision_module})
    message(FATAL_ERROR "${PROJECT_NAME}: the vision area needs the OpenCV module ${sp_vision_module} (libopencv-dev)")
  endif()
endforeach()
add_library(${PROJECT_NAME}_vision SHARED
  src/core/object_detector.cpp
  src/core/panoramic_counts.cpp
)
target_include_directories(${PROJECT_NAME}_vision PUBLIC include)
target_link_libraries(${PROJECT_NAME}_vision PUBLIC ${PROJECT_NAME}_core opencv_objdetect opencv_dnn opencv_imgproc
  PRIVATE yaml-cpp)
set_target_properties(${PROJECT_NAME}_vision PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
install(TARGETS ${PROJECT_NAME}_vision
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# Tools: the paper's laser vs laser + vision experiment on generated worlds.
add_executable(vision_experiment src/tools/vision_experiment.cpp)
target_include_directories(vision_experiment SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vision_experiment ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_vision ${PROJECT_NAME}_core
  nlohmann_json::nlohmann_json ${catkin_LIBRARIES})
add_dependencies(vision_experiment ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS vision_experiment
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# The PlaceClassifier nodelet takes vision counts for laser + vision models (PanoramaAccumulator).
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_vision)
# The ObjectDetector nodelet in its own library (loadable into a camera driver's manager) and its node.
add_library(${PROJECT_NAME}_vision_nodelets src/nodelets/object_detector_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_vision_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_vision_nodelets ${PROJECT_NAME}_vision ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_vision_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(${PROJECT_NAME}_vision_nodelets PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
add_executable(object_detector_node src/nodes/object_detector_node.cpp)
target_include_directories(object_detector_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(object_detector_node ${catkin_LIBRARIES})
add_dependencies(object_detector_node ${PROJECT_NAME}_vision_nodelets)
# make_image_bag: video / image frames -> a bag of sensor_msgs/Image + CameraInfo.
add_executable(make_image_bag src/tools/make_image_bag.cpp)
target_include_directories(make_image_bag SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(make_image_bag ${PROJECT_NAME}_tool_common opencv_videoio opencv_imgcodecs opencv_imgproc
  ${catkin_LIBRARIES})
install(TARGETS ${PROJECT_NAME}_vision_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# bench_vision: ms per 640x480 image per detector on one core.
add_executable(bench_vision src/bench/bench_vision.cpp)
target_link_libraries(bench_vision ${PROJECT_NAME}_vision opencv_videoio opencv_imgcodecs nlohmann_json::nlohmann_json)
install(TARGETS bench_vision make_image_bag object_detector_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  foreach(t test_object_detector test_panoramic_counts test_vision_model)
    catkin_add_gtest(${t} test/unit/${t}.cpp)
    target_link_libraries(${t} ${PROJECT_NAME}_vision ${PROJECT_NAME}_core opencv_videoio opencv_imgcodecs
      GTest::gtest_main)
  endforeach()
  catkin_add_gtest(test_vision_tools test/unit/test_vision_tools.cpp)
  target_compile_definitions(test_vision_tools PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  target_link_libraries(test_vision_tools GTest::gtest_main)
  add_dependencies(test_vision_tools bench_vision make_image_bag vision_experiment)
  # The nodelet on a bag of vtest.avi frames written at test time by make_image_bag.
  add_rostest_gtest(test_object_detector_ros test/rostest/object_detection.test test/ros/test_object_detector.cpp)
  target_include_directories(test_object_detector_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_object_detector_ros ${catkin_LIBRARIES})
  target_compile_definitions(test_object_detector_ros PRIVATE
    MAKE_IMAGE_BAG="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/make_image_bag")
  add_dependencies(test_object_detector_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_vision_nodelets
    make_image_bag)
  # A laser + vision model in the PlaceClassifier node on the shipped bag (scans + /camera/objects), stock hztest.
  add_rostest(test/rostest/vision_place_classification.test DEPENDENCIES place_classifier_node)
endif()
# [vision end]

# =====================================================================================================================
# Dempster-Shafer fusion and room segmentation (issue 8): ROS-free library, nodelet library, tools, tests.
# [fusion begin]
# -- room segmentation
# ROS-free segmentation library (OpenCV): room_segmentation.h. --no-undefined: no ROS symbol can slip in.
add_library(${PROJECT_NAME}_segmentation SHARED
  src/core/room_segmentation.cpp
)
target_include_directories(${PROJECT_NAME}_segmentation PUBLIC include)
target_link_libraries(${PROJECT_NAME}_segmentation PUBLIC ${PROJECT_NAME}_core ${OpenCV_LIBS})
set_target_properties(${PROJECT_NAME}_segmentation PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
install(TARGETS ${PROJECT_NAME}_segmentation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
# Tools: segment_rooms (map YAML -> colour PNG + room-id PNG), evaluate_segmentation (Bormann et al.'s metric).
set(SEMANTIC_PLACES_SEGMENTATION_TOOLS evaluate_segmentation segment_rooms)
foreach(tool ${SEMANTIC_PLACES_SEGMENTATION_TOOLS})
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_segmentation ${PROJECT_NAME}_core
    yaml-cpp nlohmann_json::nlohmann_json)
endforeach()
# bench_segmentation: all methods on all ground-truth maps (dev/experiments/segmentation.md).
add_executable(bench_segmentation src/bench/bench_segmentation.cpp)
target_link_libraries(bench_segmentation ${PROJECT_NAME}_segmentation ${PROJECT_NAME}_core)
install(TARGETS bench_segmentation ${SEMANTIC_PLACES_SEGMENTATION_TOOLS}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_room_segmentation test/unit/test_room_segmentation.cpp)
  target_link_libraries(test_room_segmentation ${PROJECT_NAME}_segmentation ${PROJECT_NAME}_core GTest::gtest_main)
  # The segmentation tools as a user runs them: --help, exit 2 naming the file, no partial output.
  catkin_add_gtest(test_segmentation_tools test/unit/test_segmentation_tools.cpp)
  target_compile_definitions(test_segmentation_tools PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  target_link_libraries(test_segmentation_tools ${PROJECT_NAME}_segmentation ${PROJECT_NAME}_core GTest::gtest_main)
  add_dependencies(test_segmentation_tools ${SEMANTIC_PLACES_SEGMENTATION_TOOLS})
endif()
# -- end of room segmentation
# -- fusion engine and nodelet
# ROS-free Dempster-Shafer engine and semantic map (ds_fusion.h, semantic_map.h). --no-undefined: no ROS symbol.
add_library(${PROJECT_NAME}_fusion SHARED
  src/core/ds_fusion.cpp
  src/core/semantic_map.cpp
)
target_include_directories(${PROJECT_NAME}_fusion PUBLIC include)
target_link_libraries(${PROJECT_NAME}_fusion PUBLIC ${PROJECT_NAME}_core ${OpenCV_LIBS} PRIVATE yaml-cpp)
set_target_properties(${PROJECT_NAME}_fusion PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
set(SEMANTIC_PLACES_FUSION_TOOLS evaluate_fusion learn_masses)
foreach(tool ${SEMANTIC_PLACES_FUSION_TOOLS})
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_fusion ${PROJECT_NAME}_segmentation
    ${PROJECT_NAME}_core nlohmann_json::nlohmann_json)
endforeach()
add_executable(bench_fusion src/bench/bench_fusion.cpp)
target_link_libraries(bench_fusion ${PROJECT_NAME}_fusion)
install(TARGETS ${PROJECT_NAME}_fusion
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS bench_fusion ${SEMANTIC_PLACES_FUSION_TOOLS}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# The SemanticFusion nodelet (own library: loadable without the other areas' dependencies) and its node.
add_library(${PROJECT_NAME}_fusion_nodelets src/nodelets/semantic_fusion_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_fusion_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_fusion_nodelets ${PROJECT_NAME}_fusion ${PROJECT_NAME}_segmentation
  ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_fusion_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_generate_messages_cpp
  ${PROJECT_NAME}_gencfg)
set_target_properties(${PROJECT_NAME}_fusion_nodelets PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
add_executable(semantic_fusion_node src/nodes/semantic_fusion_node.cpp)
target_include_directories(semantic_fusion_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(semantic_fusion_node ${catkin_LIBRARIES})
add_dependencies(semantic_fusion_node ${PROJECT_NAME}_fusion_nodelets)
install(TARGETS ${PROJECT_NAME}_fusion_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS semantic_fusion_node
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  foreach(t test_ds_fusion test_semantic_map)
    catkin_add_gtest(${t} test/unit/${t}.cpp)
    target_link_libraries(${t} ${PROJECT_NAME}_fusion GTest::gtest_main)
  endforeach()
  # learn_masses and evaluate_fusion as a user runs them.
  catkin_add_gtest(test_fusion_tools test/unit/test_fusion_tools.cpp)
  target_compile_definitions(test_fusion_tools PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}" PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_fusion_tools ${PROJECT_NAME}_fusion nlohmann_json::nlohmann_json GTest::gtest_main)
  add_dependencies(test_fusion_tools ${SEMANTIC_PLACES_FUSION_TOOLS})
  # The nodelet on the shipped bag (world seed 1 regenerated by world_map_publisher): layers, updates, labels, services.
  add_rostest_gtest(test_semantic_fusion test/rostest/semantic_fusion.test test/ros/test_semantic_fusion.cpp)
  target_include_directories(test_semantic_fusion SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_semantic_fusion ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(test_semantic_fusion ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_fusion_nodelets
    world_map_publisher)
  # Test helper: the map of a generated world and map -> odom for the bag's run (installed: useful for demos too).
  add_executable(world_map_publisher test/ros/world_map_publisher.cpp)
  target_include_directories(world_map_publisher SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(world_map_publisher ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  install(TARGETS world_map_publisher
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  )
  # rviz with rviz/semantic_map.rviz under Xvfb on the bag: the label colours are on the screenshot.
  add_rostest(test/rostest/semantic_map_rviz.test DEPENDENCIES ${PROJECT_NAME}_fusion_nodelets world_map_publisher)
endif()
# -- end of fusion engine and nodelet
# -- the fused map as the localizer's semantic grid (issue 8, item 5)
# ROS-free conversion SemanticGrid content -> per-cell class distributions (fused_semantic_grid.h), no MRPT.
add_library(${PROJECT_NAME}_fused_grid SHARED src/core/fused_semantic_grid.cpp)
target_include_directories(${PROJECT_NAME}_fused_grid PUBLIC include)
set_target_properties(${PROJECT_NAME}_fused_grid PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
# The localizer's ~semantic_source fusion uses it (plain signature, as the localization block's call).
target_link_libraries(${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_fused_grid)
install(TARGETS ${PROJECT_NAME}_fused_grid
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_fused_semantic_grid test/unit/test_fused_semantic_grid.cpp)
  target_link_libraries(test_fused_semantic_grid ${PROJECT_NAME}_fused_grid ${PROJECT_NAME}_localization
    GTest::gtest_main)
  # Fusion + localizer (~semantic_source fusion) on the shipped bag: the fused grid is applied, tracking holds.
  add_rostest(test/rostest/fused_localization.test DEPENDENCIES ${PROJECT_NAME}_fusion_nodelets
    ${PROJECT_NAME}_localization_nodelets test_localization)
endif()
# -- end of the fused map for the localizer
# [fusion end]

# [system begin]
# -- polygon labelling (issue 9): named polygons in map metres -> label image (ROS-free, own shared library).
add_library(${PROJECT_NAME}_polygon_labels SHARED
  src/core/polygon_labels.cpp
)
target_include_directories(${PROJECT_NAME}_polygon_labels PUBLIC include)
target_link_libraries(${PROJECT_NAME}_polygon_labels PUBLIC ${PROJECT_NAME}_core PRIVATE yaml-cpp)
set_target_properties(${PROJECT_NAME}_polygon_labels PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
add_executable(label_map src/tools/label_map.cpp)
target_link_libraries(label_map ${PROJECT_NAME}_tool_common ${PROJECT_NAME}_polygon_labels ${PROJECT_NAME}_core)
# train --maps MAP.yaml --polygons ROOMS.yaml: labels the map first (train is defined with the core tools above).
target_link_libraries(train ${PROJECT_NAME}_polygon_labels)
install(TARGETS ${PROJECT_NAME}_polygon_labels
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(TARGETS label_map
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_polygon_labels test/unit/test_polygon_labels.cpp)
  target_compile_definitions(test_polygon_labels PRIVATE PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_polygon_labels ${PROJECT_NAME}_polygon_labels ${PROJECT_NAME}_core GTest::gtest_main)
  # label_map and train --polygons as a user runs them (exit codes, messages, files), on test/data/sim_world.
  catkin_add_gtest(test_label_map_tool test/unit/test_label_map_tool.cpp)
  target_compile_definitions(test_label_map_tool PRIVATE
    TOOLS_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}" PACKAGE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_label_map_tool ${PROJECT_NAME}_core GTest::gtest_main)
  add_dependencies(test_label_map_tool label_map train)
  # launch/semantic_places.launch on the real Intel bag with rviz under Xvfb (skips without SEMANTIC_PLACES_DATA).
  add_rostest(test/rostest/system_real_bag.test DEPENDENCIES ${PROJECT_NAME}_nodelets
    ${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_fusion_nodelets)
endif()
# [system end]

# [reltime begin]
# Time going backwards (bag loops, clock resets), messages far in the future, missing tf (issue 10, item 1): the
# ROS-free detector every nodelet uses (core/time_jump_detector.h), in its own shared library.
add_library(${PROJECT_NAME}_time_jumps SHARED src/core/time_jump_detector.cpp)
target_include_directories(${PROJECT_NAME}_time_jumps PUBLIC include)
set_target_properties(${PROJECT_NAME}_time_jumps PROPERTIES LINK_FLAGS "-Wl,--no-undefined")
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_time_jumps)
target_link_libraries(${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_time_jumps)
target_link_libraries(${PROJECT_NAME}_fusion_nodelets ${PROJECT_NAME}_time_jumps)
install(TARGETS ${PROJECT_NAME}_time_jumps
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_time_jump_detector test/unit/test_time_jump_detector.cpp)
  target_link_libraries(test_time_jump_detector ${PROJECT_NAME}_time_jumps GTest::gtest_main)
  # The bag looped twice with /use_sim_time through the classifier and the localizer (resets, unchanged labels).
  add_rostest_gtest(test_time_jumps test/rostest/time_jumps.test test/ros/test_time_jumps.cpp)
  target_include_directories(test_time_jumps SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_time_jumps ${catkin_LIBRARIES})
  add_dependencies(test_time_jumps ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets
    ${PROJECT_NAME}_localization_nodelets)
  # Wall time: stamps 1 h in the future, a 2 s tf gap, the same stamps played twice (the tester plays the bag).
  add_rostest_gtest(test_time_faults test/rostest/time_faults.test test/ros/test_time_faults.cpp)
  target_include_directories(test_time_faults SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_time_faults ${catkin_LIBRARIES})
  add_dependencies(test_time_faults ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets
    ${PROJECT_NAME}_localization_nodelets)
endif()
# [reltime end]

# [soak begin]
# -- soak test and fault injection (issue 10, item 4): rostests only, no code of their own; docs/reliability.md.
if(CATKIN_ENABLE_TESTING)
  # The whole system on a long generated run at 10x (short version; `make soak` runs it for SOAK_MINUTES).
  add_rostest(test/rostest/soak.test DEPENDENCIES ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_localization_nodelets
    ${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_vision_nodelets ${PROJECT_NAME}_fusion_nodelets
    simulate_run generate_world evaluate)
  # The same with a 60 s bag looped by rosbag play -l (needs the classifier's and localizer's reset on time jumps).
  add_rostest(test/rostest/soak_loop.test DEPENDENCIES ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_localization_nodelets
    ${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_vision_nodelets ${PROJECT_NAME}_fusion_nodelets
    simulate_run generate_world evaluate)
  # Fault injection on the whole system: unload/reload of every nodelet and kill -9 of a respawned node
  # (faults_nodelets.test); tf drop-out and topic floods (faults_input.test). One test node, ~cases selects.
  add_rostest_gtest(test_faults test/rostest/faults_nodelets.test test/ros/test_faults.cpp)
  target_include_directories(test_faults SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_faults ${catkin_LIBRARIES})
  add_dependencies(test_faults ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets
    ${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_vision_nodelets
    ${PROJECT_NAME}_fusion_nodelets place_classifier_node)
  add_rostest(test/rostest/faults_input.test DEPENDENCIES test_faults)
endif()
# [soak end]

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
# The shipped demo bag (generated by `make test-data`), the default of launch/demo.launch.
install(FILES test/data/sim_run.bag test/data/sim_run.scans.jsonl
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/data
)
install(FILES nodelet_plugins.xml
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# ---------------------------------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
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
  # launch/semantic_places.launch: the whole system in one manager on the shipped bag; its rviz config under Xvfb.
  add_rostest(test/rostest/whole_system.test DEPENDENCIES ${PROJECT_NAME}_nodelets
    ${PROJECT_NAME}_localization_nodelets ${PROJECT_NAME}_door_nodelets ${PROJECT_NAME}_vision_nodelets
    ${PROJECT_NAME}_fusion_nodelets)
  add_rostest(test/rostest/rviz_system.test DEPENDENCIES ${PROJECT_NAME}_localization_nodelets)
  add_rostest_gtest(test_bad_input test/rostest/bad_input.test test/ros/test_bad_input.cpp)
  target_include_directories(test_bad_input SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_bad_input ${catkin_LIBRARIES})
  add_dependencies(test_bad_input ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_nodelets)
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
