# One GoogleTest executable per suite, one ctest entry per executable. Each module's tests
# live in tests/<module>/ with their own CMakeLists.txt.

# ctest -j starts the entries of highest COST first. Once a run has finished, its measured
# times (Testing/Temporary/CTestCostData.txt) take over; a fresh build has none and would start
# the entries in the order they were added, leaving the longest ones (the demo, MPI, training
# and interrupt suites) to run alone at the end. These are their seconds with a cold shader
# cache on two cores, so that they start first and the short ones fill the other core.
set(vkg_test_costs
    training_command_test 120 interrupt_test 110 mpi_command_test 100 demo_quick_run 70
    render_command_test 60 fault_test 60 speak_command_test 55 determinism_test 55
    mpi_clip_list_test 44 raster_test 35 imported_features_test 35 command_line_test 30
    export_files 25 clip_list_command_test 23 cli_bench_json 23 own_speaker_test 20
    hostile_cli_test 20 fit_command_test 20)

# A test's properties can only be set in the folder that added it (CMake before 3.28), so each
# folder applies the costs of its own entries once it is done (deferred by vkg_add_test).
function(vkg_apply_test_costs)
  set(costs ${vkg_test_costs})
  while(costs)
    list(POP_FRONT costs name cost)
    if(TEST ${name})
      set_tests_properties(${name} PROPERTIES COST ${cost})
    endif()
  endwhile()
endfunction()

function(vkg_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  vkg_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  vkg_reuse_test_pch(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "VKG_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}")
  get_directory_property(costs_deferred VKG_TEST_COSTS_DEFERRED)
  if(NOT costs_deferred)
    set_directory_properties(PROPERTIES VKG_TEST_COSTS_DEFERRED ON)
    cmake_language(DEFER CALL vkg_apply_test_costs)
  endif()
endfunction()

# A command-line case: `vkgesture ARGS...` must exit non-zero (exactly CODE when given: 2 for
# bad input, 1 for an internal failure) with one line on stderr of the form "error: ..."
# matching REGEX. ENV sets variables for that run.
function(vkg_add_cli_failure_test name)
  cmake_parse_arguments(T "" "REGEX;CODE" "ARGS;ENV" ${ARGN})
  if(NOT DEFINED T_CODE)
    set(T_CODE any)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_SOURCE_DIR}/tests/cli/expect_failure.sh "${T_REGEX}" ${T_CODE}
                   env ${T_ENV} $<TARGET_FILE:vkgesture> ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

vkg_add_test_pch()
add_subdirectory(common)
file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(dir ${test_dirs})
  get_filename_component(leaf ${dir} NAME)
  # common/ comes first.
  if(leaf STREQUAL "common")
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

