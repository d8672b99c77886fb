# ctest python.installed: installs the build into a fresh prefix and imports wheelset_kin from
# <prefix>/<WHEELSET_PYTHON_INSTALL_DIR> (the path the README documents), outside the build tree.
# -DBUILD_DIR=... -DPREFIX=... -DSITE=<relative install dir> -DPYTHON=<interpreter>
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE result OUTPUT_QUIET)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${result})")
endif()
set(ENV{PYTHONPATH} ${PREFIX}/${SITE})
execute_process(
  COMMAND ${PYTHON} -c
    "import wheelset_kin as wk, pathlib, sys; p = pathlib.Path(wk.__file__).resolve(); assert p.is_relative_to(pathlib.Path(sys.argv[1]).resolve()), p; c = wk.centred_contact(wk.Track(wk.Curve.line(0, 0, -0.07, 0.06), wk.Curve.arc(0, -0.3, -0.3, -0.03, 0.03), wk.TrackSetup(rail_inclination=0, rail_origin_lateral=0.75))); assert abs(c.rolling_radius - 0.46) < 1e-12; print(p)"
    ${PREFIX}
  WORKING_DIRECTORY ${PREFIX}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "the installed wheelset_kin does not import (${result})")
endif()
file(REMOVE_RECURSE ${PREFIX})
