# ctest install.consumer: cmake --install into WORK_DIR/prefix, then configure, build and
# run tests/install/consumer with find_package(shotdyn) from that prefix only.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
# Only the public headers are installed: none that needs toml++ or SUNDIALS.
foreach(private lib/io/toml_overrides.h lib/io/case/case_table.h solvers/common/sundials_handles.h
                solvers/common/sundials_support.h solvers/ida/ida_solver.h)
  if(EXISTS ${WORK_DIR}/prefix/include/shotdyn/${private})
    message(FATAL_ERROR "a private header was installed: include/shotdyn/${private}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build -G Ninja
                        -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the consumer failed: ${rc}")
endif()
