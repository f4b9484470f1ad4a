# The example processor plugin, loaded through <Plugin path="..."/>.
add_library(aura_tint MODULE tint/TintProcessor.cpp)
target_link_libraries(aura_tint PRIVATE aura aura_warnings)

# The same plugin claiming another processor API version, for the refusal test.
add_library(aura_tint_wrong_api MODULE tint/TintProcessor.cpp)
target_link_libraries(aura_tint_wrong_api PRIVATE aura aura_warnings)
target_compile_definitions(aura_tint_wrong_api PRIVATE AURA_PLUGIN_BUILT_FOR_API=999)
