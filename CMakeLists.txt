cmake_minimum_required(VERSION 3.25)
project(munes VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MUNES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MUNES_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MUNES_FUZZ "Build the libFuzzer targets of fuzz/ (clang; make fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 CONFIG QUIET)
# A ROS1 bag's chunks may be bz2 or lz4 compressed, an MCAP file's lz4 or
# zstd (bag_codec.cpp); MCAP's CRCs are zlib's crc32.
find_package(BZip2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# rosbag2's SQLite storage (.db3), read with SQLite itself.
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)

include(cmake/RosBag.cmake)

configure_file(include/munes/core/version.hpp.in
               ${CMAKE_BINARY_DIR}/generated/munes/core/version.hpp @ONLY)

# ---------------------------------------------------------------- library
# One static library, ROS-free. Each module is a folder under src/.
file(GLOB_RECURSE MUNES_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/core/*.cpp
     ${CMAKE_SOURCE_DIR}/src/sim/*.cpp
     ${CMAKE_SOURCE_DIR}/src/baro/*.cpp
     ${CMAKE_SOURCE_DIR}/src/transit/*.cpp
     ${CMAKE_SOURCE_DIR}/src/graph/*.cpp
     ${CMAKE_SOURCE_DIR}/src/odometry/*.cpp
     ${CMAKE_SOURCE_DIR}/src/loop/*.cpp
     ${CMAKE_SOURCE_DIR}/src/mapping/*.cpp
     ${CMAKE_SOURCE_DIR}/src/voxel/*.cpp
     ${CMAKE_SOURCE_DIR}/src/planning/*.cpp
     ${CMAKE_SOURCE_DIR}/src/eval/*.cpp
     ${CMAKE_SOURCE_DIR}/src/config/*.cpp
     ${CMAKE_SOURCE_DIR}/src/io/*.cpp)
list(FILTER MUNES_LIB_SOURCES EXCLUDE REGEX "/src/io/rosbag/")
add_library(munes STATIC ${MUNES_LIB_SOURCES})
target_compile_features(munes PUBLIC cxx_std_20)
target_include_directories(munes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(munes PUBLIC Eigen3::Eigen TBB::tbb yaml-cpp spdlog::spdlog
                      nlohmann_json::nlohmann_json PRIVATE embree Ceres::ceres nanoflann::nanoflann
                      BZip2::BZip2 PkgConfig::LZ4 PkgConfig::ZSTD PkgConfig::SQLITE3 ZLIB::ZLIB)
target_compile_options(munes PRIVATE -Wall -Wextra -Wno-unused-parameter)
# The sanitizer build (make asan) keeps every check but one in the ICP's inner
# loops: they enter a scope of fixed-size Eigen values per point and per
# iteration, and ASan's use-after-scope poisoning of each made an
# instrumented demo 1.8 times slower (BENCHMARKS.md, "Sanitizers").
option(MUNES_ASAN_ICP_WITHOUT_SCOPE_CHECK "registration and local map without use-after-scope" OFF)
if(MUNES_ASAN_ICP_WITHOUT_SCOPE_CHECK)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/odometry/registration.cpp
                              ${CMAKE_SOURCE_DIR}/src/odometry/local_map.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize-address-use-after-scope)
endif()

# ---------------------------------------------------------------- ROS1 bag adapter
# ROS1 message headers do not compile as C++20: this adapter is C++17 and
# exposes only plain munes types (include/munes/io/bag.hpp).
file(GLOB MUNES_ROSBAG_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/io/rosbag/*.cpp)
add_library(munes_rosbag STATIC ${MUNES_ROSBAG_SOURCES})
set_target_properties(munes_rosbag PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(munes_rosbag PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
# The adapter hands messages to the ROS-free decoders in munes (point_cloud2.hpp);
# LINK_ONLY keeps munes' C++20 requirement off this C++17 target.
target_link_libraries(munes_rosbag PUBLIC Eigen3::Eigen PRIVATE munes_ros_deps
                      $<LINK_ONLY:munes>)

# ---------------------------------------------------------------- CLI
file(GLOB MUNES_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
# The report's page template (HTML, CSS, JavaScript), compiled in.
file(GLOB MUNES_REPORT_ASSETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/report/*)
string(REPLACE ";" "|" MUNES_REPORT_ASSET_LIST "${MUNES_REPORT_ASSETS}")
set(MUNES_REPORT_HEADER ${CMAKE_BINARY_DIR}/generated/munes_report_assets.hpp)
add_custom_command(
  OUTPUT ${MUNES_REPORT_HEADER}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${MUNES_REPORT_ASSET_LIST}" -DOUTPUT=${MUNES_REPORT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${MUNES_REPORT_ASSETS} ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  VERBATIM)
add_executable(munes_cli ${MUNES_CLI_SOURCES} ${MUNES_REPORT_HEADER})
set_target_properties(munes_cli PROPERTIES OUTPUT_NAME munes)
target_link_libraries(munes_cli PRIVATE munes munes_rosbag)
if(TARGET CLI11::CLI11)
  target_link_libraries(munes_cli PRIVATE CLI11::CLI11)
endif()

# ---------------------------------------------------------------- tests, benchmarks
if(MUNES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MUNES_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------- fuzzing
# `make fuzz` configures a clang build with this on; the library is then
# compiled with -fsanitize=fuzzer-no-link,address,undefined.
if(MUNES_FUZZ)
  file(GLOB MUNES_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(src ${MUNES_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE munes)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
