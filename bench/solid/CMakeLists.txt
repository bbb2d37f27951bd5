# solid_bench: solids from 2D examples (example-only and guided) against the paper's recoloured
# scan sample, on real examples and a real MRI: time, looks-like of the solid's slices, the cube
# set's seams and periodicity, and the dependence of the colour on the scan value.
if(NOT TARGET limner_baker OR NOT TARGET limner_runtime)
  return()
endif()
add_executable(solid_bench solid_bench.cpp ${CMAKE_SOURCE_DIR}/bench/looks_like/measure.cpp)
target_link_libraries(solid_bench PRIVATE limner_baker limner_format limner_warnings TBB::tbb)
# looks_like.h names the runtime's C API types; the measure itself needs no GL.
target_include_directories(solid_bench PRIVATE ${CMAKE_SOURCE_DIR}/baker/src ${CMAKE_SOURCE_DIR}/bench/looks_like
                                               $<TARGET_PROPERTY:limner_runtime,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(solid_bench PRIVATE LIMNER_SHARED_DATA="${LIMNER_SHARED_DATA}")
