# image_diff: mean absolute difference of two PNGs of the same size (the "image at rest" check).
add_executable(image_diff image_diff.cpp)
target_link_libraries(image_diff PRIVATE PNG::PNG limner_warnings)
