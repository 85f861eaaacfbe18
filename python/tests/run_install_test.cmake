# ctest python.install: cmake --install into WORK_DIR/prefix, then import the installed package
# from a clean environment (no build-tree PYTHONPATH, HOME or PATH of this shell) and run a case
# with it; the package must find the installed shotdyn program under the prefix.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
set(check [=[
import os, sys, shotdyn
prefix = sys.argv[1]
assert shotdyn.__file__.startswith(prefix), shotdyn.__file__
assert shotdyn.program() == os.path.join(prefix, "bin", "shotdyn"), shotdyn.program()
r = shotdyn.default_case(set={"part.penetrator.elements": 4, "part.sabot.elements": 2}).run()
assert r.complete and r.at_exit["axial_velocity_m_s"] > 1000, r
assert shotdyn.info()["source"] == "<built-in default>"
print("installed shotdyn imported from", os.path.dirname(shotdyn.__file__))
]=])
execute_process(COMMAND env -i PATH=/usr/bin:/bin HOME=${WORK_DIR} PYTHONPATH=${WORK_DIR}/prefix/${SITE_DIR}
                        ${PYTHON} -c "${check}" ${WORK_DIR}/prefix
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "importing the installed package failed: ${rc}")
endif()
