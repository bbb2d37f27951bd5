# Each area owns its folder; a folder with a CMakeLists.txt is added.
include(GoogleTest)
set(LIMNER_TEST_DATA "${LIMNER_SHARED_DATA}")
file(GLOB LIMNER_TEST_AREAS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${LIMNER_TEST_AREAS})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
