cmake_minimum_required(VERSION 3.20)
project(vdbake VERSION 0.1.3 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VDBAKE_SANITIZE "Build with ASan/UBSan" OFF)
option(VDBAKE_BENCH "Build the Google Benchmark binaries" ON)
# Only the core library and the libFuzzer target of the recipe front end, with clang (its own
# build directory: scripts/fuzz uses build-fuzz).
option(VDBAKE_FUZZ "Build the recipe front-end fuzzer (clang, libFuzzer) instead of vdbake" OFF)

find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(hwy REQUIRED)

# Our own code is warning-clean; third-party headers come in as SYSTEM.
set(VDBAKE_WARNINGS -Wall -Wextra -Werror)
# Bit-exact results across machines: no FMA contraction behind our back.
set(VDBAKE_FP -ffp-contract=off)
if(VDBAKE_SANITIZE)
  # scripts/test --sanitize; the run-time options (halt on the first report) are set there.
  # -O1 -g1 (after the build type's -O2 -g, so they win): line tables are all a report needs,
  # and full debug info of OpenVDB's templates doubled the build. Measured on
  # parallel_leaf_writer.cpp (AMD EPYC): 469 s and 4.3 GB at -O2 -g with every check, 215 s at
  # -O1 -g1, 106 s without UBSan's pointer checks (below), against 63 s for Release.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # UBSan's pointer checks instrument every dereference, and OpenVDB's tree templates are little
  # else: they cost more compile time than ASan itself there. So the rooms that compile OpenVDB
  # headers (scene, bake, io, cli and their tests) leave them out, and ASan still catches what
  # most of them would (a null or out-of-bounds access faults or is reported there). The rooms
  # and suites without OpenVDB (util, noise, field, recipe: core_tests, expr_tests, the fuzzer)
  # keep every check: VDBAKE_CORE_SANITIZE turns them back on.
  set(VDBAKE_POINTER_CHECKS null,alignment,object-size,pointer-overflow,vptr,nonnull-attribute,returns-nonnull-attribute)
  add_compile_options(-fno-sanitize=${VDBAKE_POINTER_CHECKS})
  set(VDBAKE_CORE_SANITIZE -fsanitize=${VDBAKE_POINTER_CHECKS})
  # Warnings stay warnings here: GCC 12 with -fsanitize=address reports false positives inside
  # libstdc++ (-Wmaybe-uninitialized in <regex>'s std::function), and the Release build already
  # holds our code to -Werror.
  set(VDBAKE_WARNINGS -Wall -Wextra)
endif()
if(VDBAKE_FUZZ)
  # Coverage for libFuzzer in everything it calls; any UBSan finding stops the run.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per room of src/, linked along the arrows of src/layers.txt. Each room's
# include path is a directory holding one link, ROOM -> src/ROOM, and it reaches a dependent
# only through target_link_libraries: a room sees the include paths of the rooms it links
# (transitively) and no others, so an upward #include "room/file.h" fails to compile.
# scripts/check_layers (the `layers` test) checks the same table on the sources themselves.
#
# A room with OpenVDB keeps its light files (layers.txt's `light` lines: the executable's) in a
# second library, vdbake_ROOM_light, which links only the light side of its rooms (never
# OpenVDB), and vdbake_ROOM links it: the test binaries link vdbake_ROOM and get both. The rest
# is position-independent code for the OpenVDB module (vdbake_openvdb, below).
file(STRINGS ${CMAKE_SOURCE_DIR}/src/layers.txt VDBAKE_LAYER_LINES REGEX "^[a-z]+ .*(yes|no)$")
file(STRINGS ${CMAKE_SOURCE_DIR}/src/layers.txt VDBAKE_LIGHT_LINES REGEX "^light ")
set(VDBAKE_LIGHT_FILES)
foreach(line IN LISTS VDBAKE_LIGHT_LINES)
  string(REGEX MATCHALL "[^ \t]+" words "${line}")
  list(POP_FRONT words)
  list(APPEND VDBAKE_LIGHT_FILES ${words})
endforeach()
# The rooms without OpenVDB headers (the sanitizer build checks them with every UBSan check).
set(VDBAKE_CORE_ROOMS util noise field recipe)
function(vdbake_room room)
  set(light)
  set(rest)
  foreach(source IN LISTS ARGN)
    string(REGEX REPLACE "^src/(.*)\\.cpp$" "\\1" stem "${source}")
    if(stem IN_LIST VDBAKE_LIGHT_FILES)
      list(APPEND light ${source})
    else()
      list(APPEND rest ${source})
    endif()
  endforeach()
  set(dir ${CMAKE_BINARY_DIR}/rooms/${room})
  file(MAKE_DIRECTORY ${dir})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${room} ${dir}/${room} SYMBOLIC)
  set(deps)
  foreach(line IN LISTS VDBAKE_LAYER_LINES)
    string(REGEX MATCHALL "[^ \t]+" words "${line}")
    list(POP_FRONT words name)
    list(POP_BACK words)
    if(name STREQUAL room)
      list(REMOVE_ITEM words "-")
      set(deps ${words})
    endif()
  endforeach()
  add_library(vdbake_${room} STATIC ${rest})
  set(targets vdbake_${room})
  # What a light file of a room that links this one may link: this room when it has no OpenVDB,
  # else its light library and the light side of the rooms it links.
  set(light_side)
  if(room IN_LIST VDBAKE_CORE_ROOMS)
    set(light_side vdbake_${room})
  else()
    set_target_properties(vdbake_${room} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(vdbake_${room} PRIVATE -fno-semantic-interposition)
    foreach(dep IN LISTS deps)
      get_property(dep_light GLOBAL PROPERTY vdbake_light_side_${dep})
      list(APPEND light_side ${dep_light})
    endforeach()
    if(light)
      add_library(vdbake_${room}_light STATIC ${light})
      list(APPEND targets vdbake_${room}_light)
      target_link_libraries(vdbake_${room}_light PUBLIC ${light_side})
      target_link_libraries(vdbake_${room} PUBLIC vdbake_${room}_light)
      list(PREPEND light_side vdbake_${room}_light)
    endif()
    list(REMOVE_DUPLICATES light_side)
  endif()
  set_property(GLOBAL PROPERTY vdbake_light_side_${room} ${light_side})
  foreach(target IN LISTS targets)
    target_include_directories(${target} PUBLIC ${dir})
    target_compile_options(${target} PRIVATE ${VDBAKE_WARNINGS} ${VDBAKE_FP})
    if(room IN_LIST VDBAKE_CORE_ROOMS)
      target_compile_options(${target} PRIVATE ${VDBAKE_CORE_SANITIZE})
    endif()
  endforeach()
  foreach(dep IN LISTS deps)
    target_link_libraries(vdbake_${room} PUBLIC vdbake_${dep})
  endforeach()
endfunction()

# Rooms without OpenVDB headers: they compile fast, and the fuzzer needs no more than these.
vdbake_room(util
  src/util/json.cpp
  src/util/input_file.cpp
  src/util/suggest.cpp
  src/util/number_text.cpp
  src/util/vdb_check.cpp
  src/util/command_line.cpp
)
vdbake_room(noise
  src/noise/noise_simd.cpp
  src/noise/grid_simd.cpp
  src/noise/noise_reference.cpp
  src/noise/worley.cpp
  src/noise/worley_simd.cpp
  src/noise/worley_leaf.cpp
  src/noise/noise_batch.cpp
  src/noise/precision.cpp
  src/noise/simplex_simd.cpp
  src/noise/simplex_reference.cpp
  src/noise/noise4_simd.cpp
  src/noise/noise4_reference.cpp
  src/noise/gradient_simd.cpp
  src/noise/gradient_reference.cpp
  src/noise/half_float_simd.cpp
  src/noise/sine_simd.cpp
)
target_link_libraries(vdbake_noise PRIVATE hwy::hwy)
vdbake_room(field
  src/field/nodes_cellular.cpp
  src/field/expr_lexer.cpp
  src/field/expr_parser.cpp
  src/field/expr_node.cpp
  src/field/expr_bounds.cpp
  src/field/nodes_noise.cpp
  src/field/fractal.cpp
  src/field/fractal_bounds.cpp
  src/field/octave_schedule.cpp
  src/field/param_groups.cpp
  src/field/nodes_vector.cpp
  src/field/nodes_shape.cpp
  src/field/nodes_warp.cpp
  src/field/nodes_flame.cpp
  src/field/nodes_pattern.cpp
  src/field/registry.cpp
  src/field/program.cpp
  src/field/color_ramp.cpp
  src/field/blackbody.cpp
  src/field/param_json.cpp
  src/field/kind_listing.cpp
)
vdbake_room(recipe
  src/recipe/toml_util.cpp
  src/recipe/overrides.cpp
  src/recipe/recipe.cpp
  src/recipe/grid_types.cpp
  src/recipe/string_location.cpp
  src/recipe/hash.cpp
  src/recipe/toml_depth.cpp
  src/recipe/recipe_json.cpp
  src/recipe/render_look.cpp
  src/recipe/recipe_edit.cpp
  src/recipe/grid_type_listing.cpp
)
target_link_libraries(vdbake_recipe PUBLIC tomlplusplus::tomlplusplus)

if(VDBAKE_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(Imath REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)

# The executable's allocator (see src/cli/allocator.cpp). Not under the sanitizers: ASan brings
# its own malloc, and two allocators in one process is the bug it would then report.
if(NOT VDBAKE_SANITIZE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(jemalloc REQUIRED IMPORTED_TARGET jemalloc)
endif()

# The rooms that use OpenVDB (and OpenEXR, PNG for the files).
set(VDBAKE_OPENVDB OpenVDB::openvdb TBB::tbb Imath::Imath)
vdbake_room(scene
  src/scene/mesh_file.cpp
  src/scene/mesh_obj.cpp
  src/scene/mesh_ply.cpp
  src/scene/mesh_sdf.cpp
  src/scene/grid_range.cpp
  src/scene/sdf_mask.cpp
  src/scene/nodes_level_set.cpp
  src/scene/nodes_mesh.cpp
  src/scene/scene_kinds.cpp
  src/scene/scene_factories.cpp
  src/scene/sdf_mask_params.cpp
)
target_link_libraries(vdbake_scene PUBLIC ${VDBAKE_OPENVDB})
vdbake_room(bake
  src/bake/culling.cpp
  src/bake/cull_report.cpp
  src/bake/cost_model.cpp
  src/bake/probe_boxes.cpp
  src/bake/region.cpp
  src/bake/partition.cpp
  src/bake/baker.cpp
  src/bake/adaptive.cpp
  src/bake/box_error.cpp
  src/bake/verify_error.cpp
  src/bake/bake_settings.cpp
  src/bake/memory_estimate.cpp
  src/bake/progress.cpp
  src/bake/tradeoff.cpp
  src/bake/pilot_census.cpp
  src/bake/target_error.cpp
)
target_link_libraries(vdbake_bake PUBLIC ${VDBAKE_OPENVDB})
vdbake_room(io
  src/io/atomic_file.cpp
  src/io/checked_writer.cpp
  src/io/checked_streambuf.cpp
  src/io/fault_injection.cpp
  src/io/output_set.cpp
  src/io/temp_name.cpp
  src/io/temp_registry.cpp
  src/io/vdb_file.cpp
  src/io/parallel_leaf_writer.cpp
  src/io/fast_leaf_buffers.cpp
  src/io/compression_kind.cpp
  src/io/nanovdb_codec.cpp
  src/io/vdb_compression.cpp
  src/io/slice.cpp
  src/io/exr_writer.cpp
  src/io/png_writer.cpp
  src/io/bake_output.cpp
  src/io/frame_sequence_writer.cpp
  src/io/grid_compare.cpp
  src/io/merge_parts.cpp
  src/io/plot_svg.cpp
  src/io/probe_cache.cpp
  src/io/nanovdb_writer.cpp
  src/io/usda_writer.cpp
  src/io/usd_volume.cpp
  src/io/nanovdb_budget.cpp
  src/io/vdb_sequence.cpp
  src/io/vdb_info.cpp
)
target_link_libraries(vdbake_io PUBLIC ${VDBAKE_OPENVDB} OpenEXR::OpenEXR OpenEXR::Iex PNG::PNG)
target_compile_definitions(vdbake_io PRIVATE VDBAKE_VERSION_STRING="${PROJECT_VERSION}")

# The jobs a command asks for: the bake request declared once, the bake pipeline and frame loop,
# farm parts, plan, spec and Slurm job sets, target errors and memory refusal.
vdbake_room(job
  src/job/bake_request.cpp
  src/job/bake_key.cpp
  src/job/farm_spec.cpp
  src/job/bake_accuracy.cpp
  src/job/target_resolution.cpp
  src/job/bake_parts.cpp
  src/job/frames.cpp
  src/job/memory_limit.cpp
  src/job/nanovdb_request.cpp
  src/job/farm_plan.cpp
  src/job/farm_job.cpp
  src/job/slurm_scripts.cpp
  src/job/job_files.cpp
  src/job/bake_events.cpp
  src/job/bake_job.cpp
  src/job/tradeoff_job.cpp
  src/job/convert_job.cpp
  src/job/slice_job.cpp
)
target_compile_definitions(vdbake_job PRIVATE VDBAKE_VERSION="${PROJECT_VERSION}")

# The subcommands (CLI11): only map arguments to the rooms below. main.cpp is the executable's.
vdbake_room(cli
  src/cli/cmd_bake.cpp
  src/cli/cmd_list.cpp
  src/cli/cmd_info.cpp
  src/cli/cmd_slice.cpp
  src/cli/cmd_tradeoff.cpp
  src/cli/vdb_input.cpp
  src/cli/cmd_levelset.cpp
  src/cli/bake_request_options.cpp
  src/cli/cmd_farm.cpp
  src/cli/cmd_merge.cpp
  src/cli/cmd_convert.cpp
  src/cli/nanovdb_option.cpp
  src/cli/compression_option.cpp
  src/cli/cmd_compare.cpp
  src/cli/cmd_recipe.cpp
  src/cli/cmd_set.cpp
  src/cli/recipe_input.cpp
  src/cli/json_bake_events.cpp
  src/cli/text_bake_events.cpp
  src/cli/standby.cpp
  src/cli/openvdb_module.cpp
  src/cli/openvdb_module_entry.cpp
)
target_link_libraries(vdbake_cli_light PUBLIC CLI11::CLI11)
target_compile_definitions(vdbake_cli_light PUBLIC VDBAKE_VERSION="${PROJECT_VERSION}")

# The OpenVDB module (src/cli/openvdb_module.h): the rooms' code that is not light, beside the
# executable, which loads it for the commands that need OpenVDB. It links OpenVDB and the file
# formats, and finds everything else (the light rooms, toml++, Highway, the C++ runtime) in the
# executable, which exports its symbols: one copy of each room in the process.
set(VDBAKE_MODULE_FILE vdbake_openvdb.so)
add_library(vdbake_openvdb MODULE $<TARGET_OBJECTS:vdbake_scene> $<TARGET_OBJECTS:vdbake_bake>
  $<TARGET_OBJECTS:vdbake_io> $<TARGET_OBJECTS:vdbake_job> $<TARGET_OBJECTS:vdbake_cli>)
target_link_libraries(vdbake_openvdb PRIVATE ${VDBAKE_OPENVDB} OpenEXR::OpenEXR OpenEXR::Iex PNG::PNG)
# Its own functions bind inside it: fewer symbol lookups when it loads.
target_link_options(vdbake_openvdb PRIVATE LINKER:-Bsymbolic-functions)
set_target_properties(vdbake_openvdb PROPERTIES PREFIX "" SUFFIX "" OUTPUT_NAME ${VDBAKE_MODULE_FILE}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(vdbake_cli_light PRIVATE VDBAKE_OPENVDB_MODULE="${VDBAKE_MODULE_FILE}")

# The executable: main and every light object (whole: the module may call any of them). The
# libraries after them only carry the include paths and the third-party libraries; nothing of
# OpenVDB, OpenEXR, PNG or TBB is linked (tests/cli_startup.sh checks that list, recipe and set
# never load any of it).
set(VDBAKE_LIGHT_LIBRARIES vdbake_util vdbake_noise vdbake_field vdbake_recipe vdbake_scene_light vdbake_io_light
  vdbake_job_light vdbake_cli_light)
add_executable(vdbake src/cli/main.cpp)
foreach(lib IN LISTS VDBAKE_LIGHT_LIBRARIES)
  target_sources(vdbake PRIVATE $<TARGET_OBJECTS:${lib}>)
endforeach()
target_compile_options(vdbake PRIVATE ${VDBAKE_WARNINGS})
target_link_libraries(vdbake PRIVATE vdbake_cli_light ${CMAKE_DL_LIBS})
set_target_properties(vdbake PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} ENABLE_EXPORTS ON)
if(NOT VDBAKE_SANITIZE)
  target_sources(vdbake PRIVATE src/cli/allocator.cpp)
  target_link_libraries(vdbake PRIVATE PkgConfig::jemalloc)
endif()
add_dependencies(vdbake vdbake_openvdb)  # building vdbake builds the whole program

enable_testing()
add_subdirectory(tests)
