find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED)  # the browser tests read Chromium's PNG screenshots
include(GoogleTest)

# One test binary per file, named after it.
file(GLOB MUNES_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${MUNES_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE munes munes_rosbag GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MUNES_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MUNES_REAL_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data/real"
    MUNES_CLI="$<TARGET_FILE:munes_cli>")
  if(name STREQUAL "test_report")
    target_link_libraries(${name} PRIVATE ZLIB::ZLIB)
  endif()
  add_dependencies(${name} munes_cli)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endforeach()
