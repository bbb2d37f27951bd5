add_executable(sample_select_bench sample_select_bench.cpp)
target_link_libraries(sample_select_bench PRIVATE limner_baker limner_format limner_warnings ZLIB::ZLIB)
target_include_directories(sample_select_bench PRIVATE ${CMAKE_SOURCE_DIR}/baker/src)
target_compile_definitions(sample_select_bench PRIVATE LIMNER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
