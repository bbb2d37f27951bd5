# Tools every part shares, with no dependency of their own: Result/Error (errors as values),
# the exit codes of the command-line tools, and TempFile (write beside, then rename).
add_library(limner_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/result.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/temp_file.cpp)
target_include_directories(limner_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(limner_common PRIVATE $<BUILD_INTERFACE:limner_warnings>)
