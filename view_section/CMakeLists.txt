# limner_view_section: the VIEW section's JSON schema (SPEC.md "VIEW"). Apart from format/, which
# depends on zstd and xxHash only; the player tool and the baker link it, the runtime library not.
add_library(limner_view_section STATIC src/view_section.cpp)
target_include_directories(limner_view_section PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(limner_view_section PUBLIC limner_format_read PRIVATE limner_warnings nlohmann_json::nlohmann_json)
