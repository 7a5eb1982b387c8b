find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)  # the browser tests read Chromium's PNG screenshots
include(GoogleTest)

# A test's time limit: the sanitizer build runs several times slower.
set(MUNES_TEST_TIMEOUT 300 CACHE STRING "seconds each test may take")

# The tour recording the end-to-end tests share (support/tour_run.hpp): made
# once per ctest run by the fixture `tour`, removed after its last user.
set(MUNES_TOUR_DIR ${CMAKE_CURRENT_BINARY_DIR}/tour)
set(MUNES_TOUR_USERS test_map_cli test_map_voxelizer test_report)
add_executable(prepare_tour prepare_tour.cpp)
target_link_libraries(prepare_tour PRIVATE munes)
target_include_directories(prepare_tour PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(prepare_tour PRIVATE MUNES_CLI="$<TARGET_FILE:munes_cli>")
add_dependencies(prepare_tour munes_cli)
add_test(NAME Fixture.MakeTheTour COMMAND prepare_tour ${MUNES_TOUR_DIR})
add_test(NAME Fixture.RemoveTheTour COMMAND ${CMAKE_COMMAND} -E rm -rf ${MUNES_TOUR_DIR})
set_tests_properties(Fixture.MakeTheTour PROPERTIES FIXTURES_SETUP tour TIMEOUT ${MUNES_TEST_TIMEOUT})
set_tests_properties(Fixture.RemoveTheTour PROPERTIES FIXTURES_CLEANUP tour)

# One test binary per file, named after it.
file(GLOB MUNES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MUNES_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE munes munes_rosbag GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MUNES_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MUNES_REAL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/real"  # data/real/README.md
    MUNES_CLI="$<TARGET_FILE:munes_cli>")
  if(name STREQUAL "test_report")
    target_link_libraries(${name} PRIVATE ZLIB::ZLIB)
  endif()
  add_dependencies(${name} munes_cli)
  set(properties TIMEOUT ${MUNES_TEST_TIMEOUT})
  if(name IN_LIST MUNES_TOUR_USERS)
    list(APPEND properties FIXTURES_REQUIRED tour ENVIRONMENT MUNES_TEST_TOUR=${MUNES_TOUR_DIR})
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES ${properties})
endforeach()
