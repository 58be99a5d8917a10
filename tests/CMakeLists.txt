find_package(GTest REQUIRED)
include(GoogleTest)

# Labels choose suites (ctest -L / -LE): `unit` the gtest binaries, `cli` the binary end to end,
# `blender` renders through Blender, `slurm` needs a Slurm cluster (the farm tests), `heavy` is
# slow (minutes under the sanitizers). The sanitizer run in .ci/run leaves out blender, slurm
# and heavy: see "Tests and CI" in docs/internals.md for its budget.

# Unit tests of the kernels, recipe and expr layers (no OpenVDB: fast to compile).
add_executable(core_tests
  noise_test.cpp
  noise4_test.cpp
  leaf_grid_test.cpp
  recipe_test.cpp
  nodes_test.cpp
  fractal_test.cpp
  bounds_test.cpp
  fbm_box_bounds_test.cpp
  worley_test.cpp
  worley_leaf_test.cpp
  sine_test.cpp
  expr_bounds_test.cpp
  precision_test.cpp
  json_test.cpp
  hostile_input_test.cpp
  command_line_test.cpp
)
target_compile_options(core_tests PRIVATE ${VDBAKE_WARNINGS} ${VDBAKE_CORE_SANITIZE})
target_link_libraries(core_tests PRIVATE vdbake_recipe GTest::gtest_main)
# Label unit-core: `-L unit` (a regex) still selects them, `-L core` selects them alone (CI's
# sanitizer stage).
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit-core)

# The expr language; its own binary because it counts allocations by replacing operator new.
add_executable(expr_tests expr_test.cpp)
target_compile_options(expr_tests PRIVATE ${VDBAKE_WARNINGS} ${VDBAKE_CORE_SANITIZE})
target_link_libraries(expr_tests PRIVATE vdbake_recipe GTest::gtest_main)
gtest_discover_tests(expr_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit-core)

# The bake, files and slices.
add_executable(bake_tests bake_test.cpp extremes_test.cpp determinism_test.cpp write_layer_test.cpp limits_test.cpp
  partition_test.cpp parallel_leaf_writer_test.cpp half_float_test.cpp fast_leaf_buffers_test.cpp bake_settings_test.cpp
  frame_sequence_writer_test.cpp)
target_compile_options(bake_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(bake_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
target_compile_definitions(bake_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(bake_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The NanoVDB writer read back with NanoVDB (its own binary: NanoVDB's headers are heavy).
add_executable(outputs_tests nanovdb_writer_test.cpp)
target_compile_options(outputs_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(outputs_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
gtest_discover_tests(outputs_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The bake request's one declaration: spec round trip, part and merge argv from the table.
# Light (no OpenVDB): compiles in seconds.
add_executable(job_tests job_test.cpp)
target_compile_options(job_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(job_tests PRIVATE vdbake_job_light GTest::gtest_main)
gtest_discover_tests(job_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The bake key built from the request table: byte for byte the former key text.
add_executable(bake_key_tests bake_key_test.cpp)
target_compile_options(bake_key_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(bake_key_tests PRIVATE vdbake_job GTest::gtest_main)
target_compile_definitions(bake_key_tests PRIVATE VDBAKE_VERSION="${PROJECT_VERSION}")
gtest_discover_tests(bake_key_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# vdbake tradeoff: the measurement and plot, and the command end to end.
add_executable(tradeoff_tests tradeoff_test.cpp)
target_compile_options(tradeoff_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(tradeoff_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
target_compile_definitions(tradeoff_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(tradeoff_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
add_test(NAME cli_tradeoff COMMAND ${CMAKE_SOURCE_DIR}/tests/tradeoff_cli.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_tradeoff PROPERTIES LABELS cli)

# The command line end to end: exit codes, messages, files left behind.
add_test(NAME cli_bad_input COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_bad_input.sh $<TARGET_FILE:vdbake>)
# Hostile sizes and files: dry runs of 1e15-1e21 voxels, NaN regions, degenerate meshes,
# damaged .vdb files.
add_test(NAME cli_limits COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_limits.sh $<TARGET_FILE:vdbake>)
set_tests_properties(cli_limits PROPERTIES TIMEOUT 600)

add_test(NAME cli_hostile_input COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_hostile_input.sh $<TARGET_FILE:vdbake>)
set_tests_properties(cli_hostile_input PROPERTIES TIMEOUT 300)
# The write layer end to end: injected faults (VDBAKE_FAULT) at every step of bake, slice and
# levelset, special output files; signals during the write and the stale-temporary sweep; a
# bake into a full file system (root only: a 2 MiB tmpfs; skipped, not passed, elsewhere).
add_test(NAME write_faults COMMAND ${CMAKE_SOURCE_DIR}/tests/write_faults.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(write_faults PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME write_signals COMMAND ${CMAKE_SOURCE_DIR}/tests/write_signals.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(write_signals PROPERTIES TIMEOUT 300 LABELS cli)
add_test(NAME write_full_disk COMMAND ${CMAKE_SOURCE_DIR}/tests/write_full_disk.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(write_full_disk PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS cli)
# The recipe's [render] table: defaults by look and by grids, values, --set, errors.
add_test(NAME cli_render_look COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_render_look.sh $<TARGET_FILE:vdbake>)
set_tests_properties(cli_render_look PROPERTIES TIMEOUT 60 LABELS cli)
add_test(NAME cli_bundled_recipes COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_recipes.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_bad_input cli_bundled_recipes PROPERTIES LABELS cli)
add_test(NAME blender_render_marble COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_marble.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_render_marble PROPERTIES TIMEOUT 900 LABELS blender)
# Blender 4.2+'s USD import (the bpy module from scripts/blender-env) reads vdbake's .usda.
add_test(NAME blender_usd_import COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_usd_import.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_usd_import PROPERTIES TIMEOUT 900 LABELS blender)

# The rooms' includes follow src/layers.txt (scripts/check_layers): file:line of any that does not.
add_test(NAME layers COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_layers ${CMAKE_SOURCE_DIR}/src)
set_tests_properties(layers PROPERTIES LABELS lint)

# The node reference in docs/recipes.md is generated from the registry; it must not go stale
# (`build/vdbake list --markdown | scripts/doc_region docs/recipes.md nodes --update` rewrites it).
add_test(NAME docs_nodes_current COMMAND sh -c
  "$<TARGET_FILE:vdbake> list --markdown | ${CMAKE_SOURCE_DIR}/scripts/doc_region ${CMAKE_SOURCE_DIR}/docs/recipes.md nodes")
set_tests_properties(docs_nodes_current PROPERTIES LABELS cli)
# docs/cli.md's bake-option table is generated from the declaration (src/job/bake_request.cpp);
# it must not drift (`build/vdbake list --bake-options | scripts/doc_region docs/cli.md
# bake-options --update` rewrites it).
add_test(NAME docs_cli_options COMMAND sh -c
  "$<TARGET_FILE:vdbake> list --bake-options | ${CMAKE_SOURCE_DIR}/scripts/doc_region ${CMAKE_SOURCE_DIR}/docs/cli.md bake-options")
set_tests_properties(docs_cli_options PROPERTIES LABELS cli)

# README.md and docs/**/*.md: every relative link and #anchor resolves, no page names a machine's
# own folders (scripts/check_docs; no build needed, well under a second).
add_test(NAME docs_links COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_docs ${CMAKE_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS lint)

# Benchmarks (Google Benchmark): every node kind per SIMD target, and the bake pipeline. Not a
# ctest test; scripts/bench and docs/bench.md use it.
if(VDBAKE_BENCH)
  find_package(benchmark REQUIRED)
  # The measurements behind docs/accuracy.md (scripts/accuracy_targets, scripts/fit_cost_model):
  # they time bakes, so no ctest test runs them.
  add_executable(accuracy_bench bench/accuracy_bench.cpp)
  target_compile_options(accuracy_bench PRIVATE ${VDBAKE_WARNINGS})
  target_link_libraries(accuracy_bench PRIVATE vdbake_job)
  add_executable(bench_nodes bench/bench_nodes.cpp)
  target_compile_options(bench_nodes PRIVATE ${VDBAKE_WARNINGS})
  target_compile_definitions(bench_nodes PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_libraries(bench_nodes PRIVATE vdbake_io vdbake_scene benchmark::benchmark)
  # scripts/bench_simd and scripts/bench_peer's parsing of what they report (tiny sizes, no peer).
  add_test(NAME bench_scripts COMMAND ${CMAKE_SOURCE_DIR}/tests/bench_scripts.sh $<TARGET_FILE:vdbake>
    $<TARGET_FILE:bench_nodes>)
  set_tests_properties(bench_scripts PROPERTIES LABELS cli)
endif()

# Fire through Blender: a two-frame flame sequence, blackbody emission, and a control.
add_test(NAME blender_render_flame COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_flame.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_render_flame PROPERTIES TIMEOUT 900 LABELS blender)

# A frame's 4 farm parts side by side in Blender render like the merged file (seams measured
# against sampling noise; controls: a part missing, a part one voxel off).
add_test(NAME blender_render_parts COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_parts.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_render_parts PROPERTIES TIMEOUT 900 LABELS blender)

# Every gallery recipe baked coarse, density and color sliced, compared with tests/golden/
# (tests/golden_slices.sh ... --update rewrites the references after a deliberate change).
add_test(NAME golden_slices COMMAND ${CMAKE_SOURCE_DIR}/tests/golden_slices.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(golden_slices PROPERTIES TIMEOUT 120 LABELS cli)

# The scene masks (level_set, mesh): readers, distance fields, bounds, errors, culled = dense.
add_executable(scene_tests scene_test.cpp mesh_file_test.cpp)
target_compile_options(scene_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(scene_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
target_compile_definitions(scene_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Farm parts and merge through the command line: merged == single bake under every lever, and
# every bad set of parts refused.
add_test(NAME cli_parts_merge COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_parts_merge.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_parts_merge PROPERTIES TIMEOUT 300)
# .nvdb and .usda read back by NanoVDB's tools and usd-core (tests/usd_env.sh installs it).
add_test(NAME cli_outputs COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_outputs.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_outputs PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS cli)
# vdbake compare answers as diff does: 0 same, 1 differ, 2 trouble (missing, damaged, bad usage).
add_test(NAME cli_compare COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_compare.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_compare PROPERTIES TIMEOUT 120 LABELS cli)
# farm resolves every setting once: --target-error probed once and passed to each part as
# --sampling (no part probes; merged = a single --target-error bake), --max-memory in every task.
add_test(NAME cli_farm_settings COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_farm_settings.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_farm_settings PROPERTIES TIMEOUT 300 LABELS cli SKIP_RETURN_CODE 77)
# The Slurm files farm writes, with a stand-in scontrol (no cluster): the array limit read from
# the cluster, --max-parallel over every array, #SBATCH --output paths quoted or refused.
add_test(NAME cli_farm_scripts COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_farm_scripts.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_farm_scripts PROPERTIES TIMEOUT 120 LABELS cli)

# vdbake farm on a real single-node Slurm started by the test (root; skips where Slurm is missing).
add_test(NAME slurm_farm COMMAND ${CMAKE_SOURCE_DIR}/tests/slurm_farm.sh $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(slurm_farm PROPERTIES TIMEOUT 600 LABELS slurm SKIP_RETURN_CODE 77)

# What the Blender add-on asks of the command line: --version, list/recipe --json, set (byte for
# byte), a recipe on stdin, bake --progress json and --no-previews.
add_test(NAME cli_addon_commands COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_addon.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_addon_commands PROPERTIES TIMEOUT 120 LABELS cli)

# info FILE --json: grids, bboxes, typed metadata, the bake's key, recipe name and quality.
add_test(NAME cli_info_json COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_info_json.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_info_json PROPERTIES TIMEOUT 120 LABELS cli)

# vdbake --standby (the add-on's warm process for live previews): a handed-over command runs as
# the same arguments would, bad framing, stdin ending first, SIGTERM idle and mid-write.
add_test(NAME cli_standby COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_standby.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_standby PROPERTIES TIMEOUT 120 LABELS cli)
# Start-up: list, recipe, set and --version never load OpenVDB or the module; the rest do.
add_test(NAME cli_startup COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_startup.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_startup PROPERTIES TIMEOUT 120 LABELS cli)

# The add-on in headless Blender 3.4: install the zip, bake, import, material, sequence, render,
# parameter edits, errors, cancel (tests/blender_addon.py).
add_test(NAME blender_addon COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_addon.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_addon PROPERTIES TIMEOUT 600 LABELS blender)

# The first render shows the look: each bundled recipe through the add-on in Cycles (3.4, one
# sun, 48 voxels, 96 px, 16 samples) against its own slice: solids by contrast, gases and fire
# by brightness; marble and marble_bust at the old density x 10 must fail (docs/blender.md).
add_test(NAME blender_looks COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_looks.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_looks PROPERTIES TIMEOUT 600 LABELS blender)

# The same add-on tests in each Blender artists run (scripts/blender-env list: 4.2 LTS, 4.5 LTS,
# 5.0, each its bpy module from the Python package registry, installed on first use into the
# user cache), and Cycles renders of marble and the flame in each against 3.4's
# (tests/blender_versions.sh). A version that cannot be installed fails its tests with one line.
execute_process(COMMAND ${CMAKE_SOURCE_DIR}/scripts/blender-env list OUTPUT_VARIABLE blender_versions
  OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
string(REPLACE "\n" ";" blender_versions "${blender_versions}")
foreach(version IN LISTS blender_versions)
  # The first test of a version may download its wheel (~500 MB): the timeouts leave room.
  add_test(NAME blender_addon_${version} COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_addon.sh
    $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR} ${version})
  set_tests_properties(blender_addon_${version} PROPERTIES TIMEOUT 1800 LABELS blender)
  add_test(NAME blender_versions_${version} COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_versions.sh
    $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR} ${version})
  set_tests_properties(blender_versions_${version} PROPERTIES TIMEOUT 1800 LABELS blender)
endforeach()

# The add-on's UI path in a windowed Blender under Xvfb (modal Bake, Live Preview into its own
# folder, a newer edit cancelling a running preview); skips only where Xvfb cannot run.
add_test(NAME blender_addon_live COMMAND ${CMAKE_SOURCE_DIR}/tests/blender_addon_live.sh
  $<TARGET_FILE:vdbake> ${CMAKE_SOURCE_DIR})
set_tests_properties(blender_addon_live PROPERTIES TIMEOUT 300 LABELS blender SKIP_RETURN_CODE 77)

# Accuracy on demand (bake --target-error): whole-domain checks of the chosen settings on the
# bundled recipes at 64^3. Heavy: outside the sanitizer run.
# Adaptive sampling (bake/adaptive.h): small bakes.
add_executable(adaptive_tests adaptive_test.cpp)
target_compile_options(adaptive_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(adaptive_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
target_compile_definitions(adaptive_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(adaptive_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(pilot_census_tests pilot_census_test.cpp)
target_compile_options(pilot_census_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(pilot_census_tests PRIVATE vdbake_io vdbake_scene GTest::gtest_main)
target_compile_definitions(pilot_census_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(pilot_census_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(target_error_tests target_error_test.cpp)
target_compile_options(target_error_tests PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(target_error_tests PRIVATE vdbake_job GTest::gtest_main)
target_compile_definitions(target_error_tests PRIVATE VDBAKE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(target_error_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS heavy TIMEOUT 900)
add_test(NAME cli_target_error COMMAND ${CMAKE_SOURCE_DIR}/tests/target_error_cli.sh $<TARGET_FILE:vdbake>
  ${CMAKE_SOURCE_DIR}/recipes)
set_tests_properties(cli_target_error PROPERTIES LABELS heavy TIMEOUT 600)
