# Fuzzing and sanitizer builds of semantic_places (issue 10), outside catkin: `make fuzz`, `make sanitize`.
#
# Configured by the Makefile with Debian's clang into .ws/fuzz:
#   cmake -S fuzz -B .ws/fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
# The package's ROS-free core sources are compiled once with -fsanitize=fuzzer-no-link,address,undefined into a
# static library; each harness fuzz/fuzz_<name>.cpp links it with -fsanitize=fuzzer (libFuzzer), and the core unit
# tests link it with ASan + UBSan (target sanitize_tests). Every UBSan report aborts (-fno-sanitize-recover).
#
# Adding another area's loader is one line each (plus a seed folder fuzz/corpus/fuzz_<name>/):
#   sp_add_fuzzer(fuzz_ds_masses SOURCES ../src/core/ds_fusion.cpp LIBRARIES <its libraries>)
#   sp_add_sanitized_test(test_ds_fusion SOURCES ../src/core/ds_fusion.cpp)
cmake_minimum_required(VERSION 3.13)
project(semantic_places_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: configure with clang (-DCMAKE_CXX_COMPILER=clang++-14); libFuzzer is clang's")
endif()
set(PKG ${CMAKE_CURRENT_SOURCE_DIR}/..)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc ml)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(GTest)

set(SP_SAN_FLAGS -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-Wall -Wextra -Wpedantic)

# The core sources in main (the same list as the catkin semantic_places_core target).
set(SP_CORE_SOURCES
  adaboost.cpp atomic_file.cpp class_map.cpp decision_list.cpp evaluation.cpp hmm_filter.cpp labelled_map.cpp
  laser_features.cpp laser_scan.cpp number_format.cpp place_classifier.cpp place_model.cpp
  polygon_approximation.cpp run_simulator.cpp scan_sequence.cpp scan_simulator.cpp training.cpp world_config.cpp
  world_generator.cpp world_writer.cpp
)
list(TRANSFORM SP_CORE_SOURCES PREPEND ${PKG}/src/core/)
add_library(sp_core_instrumented STATIC ${SP_CORE_SOURCES})
target_include_directories(sp_core_instrumented PUBLIC ${PKG}/include)
target_include_directories(sp_core_instrumented SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_options(sp_core_instrumented PUBLIC ${SP_SAN_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(sp_core_instrumented PUBLIC -fsanitize=address,undefined)
target_link_libraries(sp_core_instrumented PUBLIC ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json pthread)

add_custom_target(fuzzers)
# sp_add_fuzzer(<name> [SOURCES extra.cpp...] [LIBRARIES lib...] [INCLUDES dir...]): fuzz/<name>.cpp -> <name>.
function(sp_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${F_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} SYSTEM PRIVATE ${F_INCLUDES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} sp_core_instrumented ${F_LIBRARIES})
  add_dependencies(fuzzers ${name})
endfunction()

sp_add_fuzzer(fuzz_laser_features)
sp_add_fuzzer(fuzz_place_model)
sp_add_fuzzer(fuzz_labelled_map)
sp_add_fuzzer(fuzz_scan_sequence)
# sensor_msgs/LaserScan and ros::serialization are header-only apart from librostime / libroscpp_serialization.
sp_add_fuzzer(fuzz_scan_conversion INCLUDES /usr/include LIBRARIES roscpp_serialization rostime)

# ---------------------------------------------------------------------------------------------------------------------
# The core unit tests (those that need no ROS) with ASan + UBSan: `make sanitize`.
add_custom_target(sanitize_tests)
function(sp_add_sanitized_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(san_${name} ${PKG}/test/unit/${name}.cpp ${T_SOURCES})
  target_link_libraries(san_${name} sp_core_instrumented ${T_LIBRARIES} GTest::gtest_main)
  # The core was compiled with coverage counters for libFuzzer; the fuzzer runtime without main() provides them.
  target_link_options(san_${name} PRIVATE -fsanitize=fuzzer-no-link)
  add_dependencies(sanitize_tests san_${name})
endfunction()
if(GTest_FOUND)
  foreach(t test_adaboost test_class_map test_decision_list test_evaluation test_hmm_filter test_input_limits
            test_labelled_map test_laser_features test_laser_scan test_place_classifier test_place_model
            test_polygon_approximation test_run_simulator test_scan_sequence test_scan_simulator test_training
            test_world_generator)
    sp_add_sanitized_test(${t})
  endforeach()
  sp_add_sanitized_test(test_time_jump_detector SOURCES ${PKG}/src/core/time_jump_detector.cpp)
endif()
