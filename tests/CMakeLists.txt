find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per header under unit/; checks against external references under validation/.
# The library's headers instantiate most of their templates when parsed (motion/integrator.hpp
# alone takes ~20 s of g++), so each folder is one executable compiled as one unity translation
# unit (WHEELSET_UNITY): the headers are parsed once, not once per file. The no-allocation
# tests replace the global operator new, so each of them stays an executable of its own. A test
# file must therefore not define at namespace scope a name another file of its folder defines.
function(wheelset_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE wheelset::kin wheelset_build_flags GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    WHEELSET_PROFILE_DIR="${WHEELSET_PROFILE_DIR}"
    WHEELSET_SHARED_DIR="${WHEELSET_SHARED_DIR}")
  if(TARGET wheelset-profiles)
    add_dependencies(${name} wheelset-profiles)
    target_compile_definitions(${name} PRIVATE WHEELSET_GENERATOR="$<TARGET_FILE:wheelset-profiles>")
  endif()
  if(WHEELSET_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB allocation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_allocation.cpp)
list(REMOVE_ITEM unit_sources ${allocation_sources})
wheelset_test_executable(unit_tests unit ${unit_sources})
foreach(source ${allocation_sources})
  get_filename_component(name ${source} NAME_WE)
  wheelset_test_executable(${name} unit ${source})
endforeach()
file(GLOB validation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*.cpp)
wheelset_test_executable(validation_tests validation ${validation_sources})

# Each stage's headers compile without the dependencies of later stages (g++ -M on a file that
# includes only that header; docs/architecture.md).
add_test(NAME structure.header_dependencies
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-header-dependencies ${CMAKE_CXX_COMPILER})
set_tests_properties(structure.header_dependencies PROPERTIES LABELS "unit")

# The README's header table lists exactly the umbrella's headers.
add_test(NAME structure.readme_header_table
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-header-table)
set_tests_properties(structure.readme_header_table PROPERTIES LABELS "unit")

# An outside project finds the installed package and links the targets.
add_test(NAME packaging.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -DCONSUMER_CXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(packaging.find_package_consumer PROPERTIES LABELS "packaging" TIMEOUT 600)

if(TARGET wheelset-kin)
  add_subdirectory(cli)
endif()
