# Google Benchmark programs: one per hot path. Run: build/bench/<name> --benchmark_repetitions=10
file(GLOB WHEELSET_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${WHEELSET_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE wheelset::kin wheelset_build_flags benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
                                             WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
endforeach()
if(TARGET wheelset_cli)
  target_link_libraries(bench_cli PRIVATE wheelset_cli)
else()
  set_target_properties(bench_cli PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
