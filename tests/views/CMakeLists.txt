# The VIEW schema (format/view/) and safe saves (format pack_rewrite), on the runtime fixture pack.
if(TARGET limner_runtime_fixture)
  add_executable(limner_views_tests test_view_section.cpp test_pack_rewrite.cpp)
  target_link_libraries(limner_views_tests PRIVATE limner_format_view limner_format limner_runtime_fixture limner_warnings
                                                   GTest::gtest_main)
  gtest_discover_tests(limner_views_tests DISCOVERY_TIMEOUT 60)
endif()
