# The VIEW schema (format/view/), safe saves (format pack_rewrite) and the C API's views, on the
# runtime fixture pack.
if(TARGET limner_runtime_fixture)
  add_executable(limner_views_tests test_view_section.cpp test_pack_rewrite.cpp)
  target_link_libraries(limner_views_tests PRIVATE limner_format_view limner_format limner_runtime_fixture limner_warnings
                                                   GTest::gtest_main)
  gtest_discover_tests(limner_views_tests DISCOVERY_TIMEOUT 60)
  # The C API's views, on the shared library as an app links it.
  add_executable(limner_c_api_views_tests test_c_api_views.cpp)
  target_link_libraries(limner_c_api_views_tests PRIVATE limner_runtime limner_format limner_runtime_fixture
                                                         limner_warnings GTest::gtest_main)
  gtest_discover_tests(limner_c_api_views_tests DISCOVERY_TIMEOUT 60)
endif()
