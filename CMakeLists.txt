cmake_minimum_required(VERSION 3.25)
project(wheelset_kin VERSION 0.2.0 DESCRIPTION "Exact nonlinear kinematics of a railway wheelset"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests, apps and benchmarks are built by default only when this is the top-level project (not
# for add_subdirectory users).
option(WHEELSET_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_BUILD_APPS "Build the wheelset-kin CLI and the profile generator"
       ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(WHEELSET_WERROR "Treat warnings as errors in the project's own targets" ON)
option(WHEELSET_SANITIZE "Build the project's own targets with ASan + UBSan" OFF)
option(WHEELSET_BUILD_FUZZ "Build the libFuzzer targets of the profile readers (clang only)" OFF)
option(WHEELSET_UNITY "Compile each test executable as one translation unit (unity build)" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- dependencies (Debian packages, see README) --------------------------------------------
# Guarded, so that a parent project that already provides the targets is not overridden.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)  # linear algebra, fixed-size types, the spline fit
endif()
if(NOT TARGET SUNDIALS::cvode)
  find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial)  # CVODE integrator
endif()
if(NOT TARGET Ceres::ceres)
  find_package(Ceres 2.1 REQUIRED)  # ceres::Jet autodiff, the Taylor fit
endif()
if(NOT TARGET NLopt::nlopt)
  find_package(NLopt 2.7 REQUIRED)  # global search for the centred contact
endif()

# --- the library: header-only, one target per set of dependencies ----------------------------
# Each stage of the data flow (docs/architecture.md) needs only what its headers include:
#   wheelset::core      io/, en15302/conicity.hpp, motion/linear.hpp, profile/points.hpp (std only)
#   wheelset::profiles  profile/ (splines, standard profiles, smoothing)                 + Eigen
#   wheelset::track     track/ (placement, centred contact), en15302/delta_r.hpp        + NLopt
#   wheelset::contact   contact/ (equations, solver, global check, tracker; functions.hpp
#                       also needs wheelset::track)                                     + Ceres
#   wheelset::motion    motion/ (rates, Taylor, fit, CVODE integrator)               + SUNDIALS
#   wheelset::kin       all of them (wheelset/wheelset.hpp)
add_library(wheelset_core INTERFACE)
target_include_directories(wheelset_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wheelset_core INTERFACE cxx_std_20)
add_library(wheelset_profiles INTERFACE)
target_link_libraries(wheelset_profiles INTERFACE wheelset_core Eigen3::Eigen)
add_library(wheelset_track INTERFACE)
target_link_libraries(wheelset_track INTERFACE wheelset_profiles NLopt::nlopt)
add_library(wheelset_contact INTERFACE)
target_link_libraries(wheelset_contact INTERFACE wheelset_profiles Ceres::ceres)
add_library(wheelset_motion INTERFACE)
target_link_libraries(wheelset_motion INTERFACE wheelset_contact wheelset_track SUNDIALS::cvode
                      SUNDIALS::nvecserial)
add_library(wheelset_kin INTERFACE)
target_link_libraries(wheelset_kin INTERFACE wheelset_motion)
set(WHEELSET_LIBRARY_TARGETS core profiles track contact motion kin)
foreach(name ${WHEELSET_LIBRARY_TARGETS})
  add_library(wheelset::${name} ALIAS wheelset_${name})
  set_target_properties(wheelset_${name} PROPERTIES EXPORT_NAME ${name})
endforeach()

install(TARGETS wheelset_core wheelset_profiles wheelset_track wheelset_contact wheelset_motion
                wheelset_kin EXPORT wheelset_kinTargets)
install(DIRECTORY include/wheelset DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(WHEELSET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wheelset_kin)
install(EXPORT wheelset_kinTargets NAMESPACE wheelset:: DESTINATION ${WHEELSET_CMAKE_DIR})
configure_package_config_file(cmake/wheelset_kinConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wheelset_kinConfig.cmake INSTALL_DESTINATION ${WHEELSET_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wheelset_kinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wheelset_kinConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wheelset_kinConfigVersion.cmake
        DESTINATION ${WHEELSET_CMAKE_DIR})

# --- flags for the project's own targets (not exported) ---------------------------------------
add_library(wheelset_build_flags INTERFACE)
target_compile_options(wheelset_build_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${WHEELSET_WERROR}>:-Werror>)
if(WHEELSET_SANITIZE)
  # GCC's -Wmaybe-uninitialized is unreliable on ASan-instrumented code (false positives inside
  # std::variant/std::vector); the Release configuration keeps it as an error.
  target_compile_options(wheelset_build_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(wheelset_build_flags INTERFACE -fsanitize=address,undefined)
endif()


# Where the bundled profiles and the read-only shared material live (used by tests and tools).
set(WHEELSET_PROFILE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/profiles)
get_filename_component(WHEELSET_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared ABSOLUTE)

if(WHEELSET_BUILD_APPS)
  add_subdirectory(src)
  add_subdirectory(apps)
endif()

if(WHEELSET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The Python package wheelset_kin (python/, WHEELSET_BUILD_PYTHON): it links the CLI's library.
if(WHEELSET_BUILD_APPS)
  add_subdirectory(python)
endif()

if(WHEELSET_BUILD_FUZZ)
  add_subdirectory(fuzz)  # scripts/fuzz builds and runs them
endif()

if(WHEELSET_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
