# One doctest executable per module folder (tests/<module>/*.test.cpp), one ctest each, so a
# failing module is named by ctest and modules build in parallel.
find_package(doctest CONFIG QUIET)
if(NOT doctest_FOUND)
  find_path(DOCTEST_INCLUDE_DIR doctest/doctest.h REQUIRED)
  add_library(doctest::doctest INTERFACE IMPORTED)
  target_include_directories(doctest::doctest INTERFACE ${DOCTEST_INCLUDE_DIR})
endif()


option(DESCRY_UNITY_TESTS "Compile each test module as one translation unit" ON)

add_library(descry_test_main STATIC main.cpp)
target_link_libraries(descry_test_main PUBLIC descry::descry doctest::doctest descry_dev_flags)
target_include_directories(descry_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(descry_test_main PUBLIC DESCRY_CGAL_DATA_DEFAULT="${DESCRY_CGAL_DATA}"
                           DESCRY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A module whose sanitizer run is long is split into two ctests by source file (doctest's
# --source-file filter), so that `ctest -j2` keeps both cores busy: <module>_1 runs the files
# listed here, <module>_2 every other file of the module.
set(descry_test_split_synth "*/body.test.cpp,*/remesh.test.cpp,*/skeleton.test.cpp,*/shapes.test.cpp")

file(GLOB descry_test_modules LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${descry_test_modules})
  if(IS_DIRECTORY ${dir} AND NOT dir MATCHES "/(support|install|data)$")
    get_filename_component(module ${dir} NAME)
    file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.test.cpp)
    if(sources)
      add_executable(test_${module} ${sources})
      target_link_libraries(test_${module} PRIVATE descry_test_main)
      # One translation unit per module: the heavy Eigen/descry templates are instantiated once
      # per module instead of once per file, which halves the suite's build time.
      set_target_properties(test_${module} PROPERTIES UNITY_BUILD ${DESCRY_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 0)
      if(DEFINED descry_test_split_${module})
        add_test(NAME ${module}_1 COMMAND test_${module} --source-file=${descry_test_split_${module}})
        add_test(NAME ${module}_2 COMMAND test_${module} --source-file-exclude=${descry_test_split_${module}})
        set(module_tests ${module}_1 ${module}_2)
        # Long ones first, so the other core works through the short modules meanwhile.
        set_tests_properties(${module_tests} PROPERTIES COST 1000)
      else()
        add_test(NAME ${module} COMMAND test_${module})
        set(module_tests ${module})
      endif()
      # Modules that run the built `descry` (tests/support/cli.hpp) depend on it, so building
      # one test target alone builds it too; the others need not wait for it.
      set(runs_cli FALSE)
      file(GLOB module_files CONFIGURE_DEPENDS ${dir}/*.test.cpp ${dir}/*.hpp)
      foreach(src ${module_files})
        file(STRINGS ${src} hits REGEX "support/cli\\.hpp")
        if(hits)
          set(runs_cli TRUE)
        endif()
      endforeach()
      if(DESCRY_BUILD_EXAMPLES AND runs_cli)
        add_dependencies(test_${module} descry_cli)
        set_tests_properties(${module_tests} PROPERTIES ENVIRONMENT "DESCRY_CLI=$<TARGET_FILE:descry_cli>")
      else()
        set_tests_properties(${module_tests} PROPERTIES ENVIRONMENT "DESCRY_CLI=$<TARGET_FILE_DIR:test_${module}>/descry")
      endif()
    endif()
  endif()
endforeach()

if(DESCRY_HEADER_CHECK)
  # Every public header compiled alone: one generated translation unit per header.
  file(GLOB_RECURSE public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/include/descry/*.hpp)
  # The umbrella header, the costliest to compile (~34 s), is left to tests/install: scripts/test.sh
  # builds that consumer of the installed package, whose one source includes <descry/descry.hpp> alone.
  list(REMOVE_ITEM public_headers descry/descry.hpp)
  set(check_sources)
  foreach(h ${public_headers})
    string(MAKE_C_IDENTIFIER ${h} id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include <${h}>\n#include <${h}>\n")
    list(APPEND check_sources ${src})
  endforeach()
  add_library(descry_header_check OBJECT ${check_sources})
  target_link_libraries(descry_header_check PRIVATE descry::descry descry_dev_flags)
  # Parsing and template instantiation are what this check is about; skipping code generation
  # makes it several times cheaper (no object files are written).
  target_compile_options(descry_header_check PRIVATE -fsyntax-only -O0)
endif()

# Concepts that must reject a type lacking one requirement (tests/compile_fail/CMakeLists.txt).
# Compile-time facts: checked once, in the plain build, not again under the sanitizers.
if(NOT DESCRY_SANITIZE)
  add_subdirectory(compile_fail)
endif()

add_test(NAME umbrella COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_check.cmake)

# The dependency rule of include/descry (scripts/check_layers.py), and proof that it bites: the
# same check with one planted upward include must fail.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py --root ${PROJECT_SOURCE_DIR})
  add_test(NAME layers_planted COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
           --root ${PROJECT_SOURCE_DIR} --plant mesh/eigen_mesh.hpp:sequence/roc.hpp)
  set_tests_properties(layers_planted PROPERTIES WILL_FAIL TRUE)
endif()
if(Python3_Interpreter_FOUND)
  # No function in include/descry above 120 lines but the named exceptions (scripts/check_function_length.py).
  add_test(NAME function_length COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_function_length.py
           --root ${PROJECT_SOURCE_DIR})
  # tests/ mirrors include/: every public header has tests/<module>/<header>.test.cpp but the named
  # exceptions (scripts/check_test_mirror.py); a planted header without a test must fail.
  add_test(NAME test_mirror COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_test_mirror.py
           --root ${PROJECT_SOURCE_DIR})
  add_test(NAME test_mirror_planted COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_test_mirror.py
           --root ${PROJECT_SOURCE_DIR} --plant mesh/planted.hpp)
  set_tests_properties(test_mirror_planted PROPERTIES WILL_FAIL TRUE)
  # Pairs of repeated code (the `duplicates` tool, where installed) must each be a named,
  # commented exception (scripts/check_duplicates.py); skipped where the tool is absent.
  add_test(NAME duplicates COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_duplicates.py
           --root ${PROJECT_SOURCE_DIR})
  set_tests_properties(duplicates PROPERTIES SKIP_RETURN_CODE 77)
endif()
# Formatting (.clang-format, Debian's clang-format 14): once, in the plain build.
if(NOT DESCRY_SANITIZE)
  add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
  set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The hostile corpus of issue 16 (tests/cli/hostile.py): the built descry run against every
# subcommand with malformed and degenerate files, broken folders and hostile arguments; each run
# must end without a signal, timeout or RSS above 2 GB, exit 0 or 1, one `descry: error:` line
# on exit 1, no NaN/inf printed on exit 0. Under the sanitizers a subset, with their reports.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(DESCRY_BUILD_EXAMPLES AND Python3_Interpreter_FOUND)
  set(descry_hostile_args)
  if(DESCRY_SANITIZE)
    set(descry_hostile_args --quick --sanitized --timeout 120 --rss-limit-mb 4096)
  endif()
  add_test(NAME cli_hostile
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile.py --cli $<TARGET_FILE:descry_cli>
                   ${descry_hostile_args})
  set_tests_properties(cli_hostile PROPERTIES COST 900 TIMEOUT 900)
  # scripts/tune.py's protocol end to end on a tiny generated database (tests/cli/tune_protocol.py):
  # search runs see only the training people, the chosen setting is the best training score.
  if(NOT DESCRY_SANITIZE)
    add_test(NAME tune_protocol COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_protocol.py
                                        --cli $<TARGET_FILE:descry_cli>)
    set_tests_properties(tune_protocol PROPERTIES TIMEOUT 600)
    # descry roc's --people lists, ground-truth sweeps and pair sets (tests/cli/roc_flags.py).
    add_test(NAME cli_roc_flags COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/roc_flags.py
                                        --cli $<TARGET_FILE:descry_cli>)
    set_tests_properties(cli_roc_flags PROPERTIES TIMEOUT 300)
    # scripts/threshold_curves.py: AUC against the ground-truth threshold, the plots and the
    # per-threshold verdict on the first paper's claims (tests/cli/threshold_curves.py).
    add_test(NAME threshold_curves COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/threshold_curves.py
                                           --cli $<TARGET_FILE:descry_cli>)
    set_tests_properties(threshold_curves PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
endif()
