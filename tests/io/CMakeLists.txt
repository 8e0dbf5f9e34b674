# The file component's tests (histvs::io): they need OpenCV, the library's
# own tests (tests/lib) do not.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_io_tests depth_map_file_test.cpp)
target_link_libraries(histvs_io_tests PRIVATE histvs_io opencv_imgcodecs GTest::gtest_main)
target_compile_options(histvs_io_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_io_tests DISCOVERY_TIMEOUT 60)
