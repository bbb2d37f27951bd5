# limner_format_view: the VIEW section's JSON schema (SPEC.md "VIEW"), on nlohmann-json. A sub-target
# so that the reader core (limner_format_read) stays zstd + xxHash; the player tool and the baker
# link it, the runtime library not.
add_library(limner_format_view STATIC src/view_section.cpp)
target_include_directories(limner_format_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(limner_format_view PUBLIC limner_format_read PRIVATE limner_warnings nlohmann_json::nlohmann_json)
