# The histvs::visp component in ViSP's own terms: conversions, the feature
# against the library's numbers, vpServo and the helper in closed loop on
# ViSP's simulator. C++17, as ViSP's headers require.
find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(histvs_visp_tests visp_component_test.cpp)
set_target_properties(histvs_visp_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
find_package(VISP REQUIRED COMPONENTS visp_core visp_visual_features visp_vs visp_robot visp_io)
target_link_libraries(histvs_visp_tests PRIVATE histvs_visp visp_vs visp_robot visp_io GTest::gtest_main)
target_compile_options(histvs_visp_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_visp_tests DISCOVERY_TIMEOUT 60)
