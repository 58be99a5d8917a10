# libFuzzer target of the recipe front end (configured with -DVDBAKE_FUZZ=ON and clang; see
# scripts/fuzz). It links only vdbake_recipe and the rooms below it: no OpenVDB, so the mesh and
# level_set kinds are unknown types here.
add_executable(recipe_fuzzer recipe_fuzzer.cpp)
target_compile_options(recipe_fuzzer PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(recipe_fuzzer PRIVATE vdbake_recipe)
target_link_options(recipe_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(recipe_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
