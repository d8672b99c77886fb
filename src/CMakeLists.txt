find_package(CLI11 REQUIRED)           # command-line parsing
find_package(fmt REQUIRED)             # text report formatting
find_package(nlohmann_json 3 REQUIRED) # JSON report
find_package(Threads REQUIRED)         # independent stages run in parallel
# PLplot (the figures of --out). Debian's plplotConfig.cmake fails unless every language binding
# is installed, so the C library is found directly.
find_path(PLPLOT_INCLUDE_DIR plplot.h PATH_SUFFIXES plplot REQUIRED)
find_library(PLPLOT_LIBRARY plplot REQUIRED)
find_package(ZLIB REQUIRED)            # the PNG encoder png.cpp (zlib1g-dev, a PLplot dependency)
add_library(wheelset_plplot INTERFACE)
target_include_directories(wheelset_plplot SYSTEM INTERFACE ${PLPLOT_INCLUDE_DIR})
target_link_libraries(wheelset_plplot INTERFACE ${PLPLOT_LIBRARY} ZLIB::ZLIB)
# The CLI's own code: options (cli), the computation (analysis), --local profiles, the report
# (text, JSON), the --out folder (CSV; the plots: PLplot drawing in plots.cpp, their layout in
# plot_layout.cpp, the PNG encoder in png.cpp). The executable in apps/ only calls run_cli().
add_library(wheelset_cli STATIC cli.cpp analysis.cpp local_profiles.cpp report.cpp
                                output_folder.cpp result_folder.cpp plots.cpp plot_layout.cpp
                                png.cpp perturb.cpp uncertainty.cpp design_conicity.cpp tsi.cpp conicity_map.cpp
                                batch.cpp batch_manifest.cpp batch_summary.cpp)
target_include_directories(wheelset_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The Python module (python/) links this static library into a shared object.
set_target_properties(wheelset_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(wheelset_cli PRIVATE WHEELSET_VERSION="${PROJECT_VERSION}")
target_link_libraries(wheelset_cli PUBLIC wheelset::kin
                      PRIVATE CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json wheelset_plplot
                              Threads::Threads wheelset_build_flags)
# The library's headers instantiate most of their templates when parsed (motion/integrator.hpp
# alone takes ~20 s of g++), so the CLI's sources are compiled in two unity groups (plots.cpp,
# plot_layout.cpp, png.cpp and result_folder.cpp, which do not include them, on their own).
if(WHEELSET_UNITY)
  set_target_properties(wheelset_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(analysis.cpp output_folder.cpp local_profiles.cpp uncertainty.cpp
                              design_conicity.cpp tsi.cpp conicity_map.cpp PROPERTIES UNITY_GROUP compute)
  set_source_files_properties(cli.cpp report.cpp perturb.cpp batch.cpp PROPERTIES UNITY_GROUP report)
endif()
