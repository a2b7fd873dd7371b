find_package(benchmark CONFIG REQUIRED)

# descry_add_benchmark(name) builds bench_<name>.cpp into <build>/bench/bench_<name>, optimised,
# never part of ctest.
function(descry_add_benchmark name)
  add_executable(bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE descry::descry benchmark::benchmark descry_dev_flags)
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  if(DESCRY_UNOPTIMISED_EXTRAS)
    target_compile_options(bench_${name} PRIVATE -O0 -DNDEBUG)
  else()
    target_compile_options(bench_${name} PRIVATE -O3 -DNDEBUG)
  endif()
  target_compile_definitions(bench_${name} PRIVATE DESCRY_CGAL_DATA_DEFAULT="${DESCRY_CGAL_DATA}")
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^bench_" "" name ${stem})
  descry_add_benchmark(${name})
endforeach()
