find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

# The descry command line: every cmd_<name>.cpp in examples/cli is one subcommand, its own
# translation unit (they compile in parallel), registered through `register_cmd_<name>(CLI::App&)`;
# the list of registrations is generated so subcommands never touch main.cpp.
file(GLOB descry_cli_commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_*.cpp)
list(SORT descry_cli_commands)
# For development only: -DDESCRY_CLI_ONLY="info;geodesic" builds the CLI with just those subcommands.
set(DESCRY_CLI_ONLY "" CACHE STRING "Subset of CLI subcommands to build (empty: all)")
if(DESCRY_CLI_ONLY)
  string(REPLACE ";" "|" DESCRY_CLI_ONLY_REGEX "${DESCRY_CLI_ONLY}")
  list(FILTER descry_cli_commands INCLUDE REGEX "cmd_(${DESCRY_CLI_ONLY_REGEX})\\.cpp$")
endif()
set(includes "")
set(calls "")
foreach(cmd ${descry_cli_commands})
  get_filename_component(stem ${cmd} NAME_WE)
  string(APPEND includes "void register_${stem}(CLI::App& app);\n")
  string(APPEND calls "  register_${stem}(app);\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/cli/commands.inc
     CONTENT "${includes}\ninline void register_all_commands([[maybe_unused]] CLI::App& app) {\n${calls}}\n")

# The subcommands as a library: descry::cli::run(argc, argv, registry) (cli/run.hpp), so a user's
# program can offer every subcommand over its own registered descriptors (examples/extend_*).
add_library(descry_cli_lib STATIC cli/run.cpp cli/descriptors.cpp ${descry_cli_commands})
# Compiled in batches of six sources (a unity build): every source parses Eigen, CLI11 and
# nlohmann-json and instantiates the same templates, which on a 2-core machine costs more than
# the parallelism of one source each gains. The sources stay apart (one subcommand each);
# -DDESCRY_UNITY_CLI=OFF compiles each alone.
option(DESCRY_UNITY_CLI "Compile the CLI's sources in batches (unity build)" ON)
set_target_properties(descry_cli_lib PROPERTIES UNITY_BUILD ${DESCRY_UNITY_CLI} UNITY_BUILD_BATCH_SIZE 6)
target_include_directories(descry_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/cli)
target_link_libraries(descry_cli_lib PUBLIC descry::descry CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE descry_dev_flags)
add_executable(descry_cli cli/main.cpp)
set_target_properties(descry_cli PROPERTIES OUTPUT_NAME descry)
target_link_libraries(descry_cli PRIVATE descry_cli_lib descry_dev_flags)

# Small examples: every examples/<name>/main.cpp becomes example_<name>.
option(DESCRY_BUILD_SMALL_EXAMPLES "Build examples/<name>/main.cpp besides the CLI" ON)
if(DESCRY_BUILD_SMALL_EXAMPLES)
file(GLOB example_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${example_dirs})
  get_filename_component(name ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT name STREQUAL "cli" AND EXISTS ${dir}/main.cpp)
    add_executable(example_${name} ${dir}/main.cpp)
    target_link_libraries(example_${name} PRIVATE descry::descry descry_dev_flags)
    if(name MATCHES "^extend_")
      # The "Extending descry" examples (docs/extending.md) are whole command lines over their own
      # registered descriptors, run by the tests (extend_*/test.cmake): optimised like the CLI.
      target_link_libraries(example_${name} PRIVATE descry_cli_lib)
      if(DESCRY_BUILD_TESTS AND EXISTS ${dir}/test.cmake)
        add_test(NAME example_${name}
                 COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:example_${name}> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}_work
                         -P ${dir}/test.cmake)
      endif()
    elseif(DESCRY_UNOPTIMISED_EXTRAS)
      target_compile_options(example_${name} PRIVATE -O0)
    endif()
  endif()
endforeach()
endif()
