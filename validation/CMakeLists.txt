# Validation cases: each folder holds a case file, a check against an independent
# reference (analytic or the paper) that prints PASS/FAIL, and a plot script.
#   ctest -L validation            quick sizes (part of the test suite)
#   validation/run_all.sh BUILD    full sizes, with plots (see README)
add_library(shotdyn_validation_harness STATIC common/harness.cpp common/rigid_flexible.cpp)
target_link_libraries(shotdyn_validation_harness PUBLIC shotdyn::models shotdyn::solvers PRIVATE shotdyn_warnings)
target_compile_definitions(shotdyn_validation_harness PRIVATE SHOTDYN_VALIDATION_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Debian's interpreter carries python3-matplotlib; a python3 earlier on PATH may not.
set(SHOTDYN_PLOT_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python with matplotlib, for validation plots")

function(shotdyn_validation name)
  add_executable(check_${name} ${name}/check_${name}.cpp)
  target_link_libraries(check_${name} PRIVATE shotdyn_validation_harness shotdyn_warnings)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/results/${name})
  add_test(NAME validation.${name} COMMAND check_${name} --quick --out ${out})
  set_tests_properties(validation.${name} PROPERTIES LABELS validation FIXTURES_SETUP ${name}_results TIMEOUT 900)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/plot_${name}.py)
    add_test(NAME validation.${name}.plot
             COMMAND ${SHOTDYN_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${name}/plot_${name}.py ${out})
    set_tests_properties(validation.${name}.plot PROPERTIES LABELS validation FIXTURES_REQUIRED ${name}_results)
  endif()
endfunction()

shotdyn_validation(whirl)
shotdyn_validation(whirl_two_piece)
shotdyn_validation(modal)
shotdyn_validation(column)
shotdyn_validation(conservation)
shotdyn_validation(gyro)
shotdyn_validation(rigid_flexible)
shotdyn_validation(rigid_flexible_spin)
shotdyn_validation(precession)
shotdyn_validation(convergence)
shotdyn_validation(barrel_droop)
shotdyn_validation(barrel_modes)
shotdyn_validation(moving_force)
shotdyn_validation(free_recoil)
shotdyn_validation(barrel_energy)
