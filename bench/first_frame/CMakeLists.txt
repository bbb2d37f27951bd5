# first_frame: open to first frame, before (1.1: derived at load) and after (1.2: uploaded as stored).
add_executable(first_frame first_frame.cpp)
target_link_libraries(first_frame PRIVATE limner_runtime limner_baker limner_format limner_warnings)
