# One folder per benchmark program; a folder with a CMakeLists.txt is added.
file(GLOB LIMNER_BENCHES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(b ${LIMNER_BENCHES})
  if(IS_DIRECTORY ${b} AND EXISTS ${b}/CMakeLists.txt)
    add_subdirectory(${b})
  endif()
endforeach()
