find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(hydroarc_tests
  test_rbf.cpp
)
target_link_libraries(hydroarc_tests PRIVATE hydroarc GTest::gtest GTest::gtest_main)
target_compile_options(hydroarc_tests PRIVATE ${HYDROARC_WARNINGS})
gtest_discover_tests(hydroarc_tests)
