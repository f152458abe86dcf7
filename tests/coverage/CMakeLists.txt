# SPDX-License-Identifier: MIT
# Line and branch coverage of the on-chip code (docs/coverage.md). This file is read twice:
#   - in the normal build: a second build of the project (an ExternalProject in build/coverage-gcc,
#     DR_COVERAGE_BUILD=ON) and the test `coverage` (label coverage), which runs that build's test executables and
#     gcovr, and fails when dead_reckoning/ or firmware/ is below DR_COVERAGE_MIN_LINES % of lines or
#     DR_COVERAGE_MIN_BRANCHES % of branches. The normal build stays uninstrumented;
#   - in that second build: only the libraries whose sources are in dead_reckoning/ or firmware/ get --coverage (at
#     -O0, so that lines and branches are the source's), and target dr_coverage_all builds the host test executables
#     that run them in process (DR_COVERAGE_EXES). The tools, the benchmarks and the other suites are not built there.
set(DR_COVERAGE_EXES test_core test_core_review test_core_as_cxx test_core_review_as_cxx test_calib_core ps2_tests
    test_firmware_parts test_firmware_lcd_mm test_firmware_world test_serial_commands test_calibration_store)

if(DR_COVERAGE_BUILD)
  # Every library target of the project, by walking the directory tree.
  function(_dr_cov_targets dir out)
    get_property(ts DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    get_property(subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    foreach(s IN LISTS subs)
      _dr_cov_targets(${s} sub_ts)
      list(APPEND ts ${sub_ts})
    endforeach()
    set(${out} ${ts} PARENT_SCOPE)
  endfunction()
  # The walk must see every directory: this runs at the end of the top level's configure.
  function(_dr_cov_instrument)
    _dr_cov_targets(${PROJECT_SOURCE_DIR} all)
    set(instrumented)
    foreach(t IN LISTS all)
      get_target_property(type ${t} TYPE)
      if(NOT type MATCHES "^(STATIC|OBJECT)_LIBRARY$")
        continue()
      endif()
      get_target_property(srcs ${t} SOURCES)
      get_target_property(sdir ${t} SOURCE_DIR)
      foreach(src IN LISTS srcs)
        get_filename_component(abs ${src} ABSOLUTE BASE_DIR ${sdir})
        if(abs MATCHES "^${PROJECT_SOURCE_DIR}/(dead_reckoning|firmware)/")
          target_compile_options(${t} PRIVATE --coverage -O0)
          set_property(TARGET ${t} PROPERTY INTERPROCEDURAL_OPTIMIZATION FALSE)
          list(APPEND instrumented ${t})
          break()
        endif()
      endforeach()
    endforeach()
    message(STATUS "coverage build: instrumented ${instrumented}")
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _dr_cov_instrument)

  # The executables and the folder each runs in (their own binary folder, as CTest runs them), for run_coverage.sh.
  set(_lines)
  foreach(e IN LISTS DR_COVERAGE_EXES)
    if(NOT TARGET ${e})
      message(FATAL_ERROR "tests/coverage: DR_COVERAGE_EXES names ${e}, which is not a target of this build")
    endif()
    string(APPEND _lines "$<TARGET_FILE:${e}>\t$<TARGET_FILE_DIR:${e}>\n")
  endforeach()
  file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/coverage_exes.tsv CONTENT "${_lines}")
  add_custom_target(dr_coverage_all DEPENDS ${DR_COVERAGE_EXES})
  return()
endif()

set(DR_COVERAGE_MIN_LINES 95 CACHE STRING "Least line coverage (%) of dead_reckoning/ and firmware/ (test coverage)")
set(DR_COVERAGE_MIN_BRANCHES 85 CACHE STRING "Least branch coverage (%) of dead_reckoning/ and firmware/")
option(DR_COVERAGE "Build the coverage-instrumented second build and run the test `coverage` (needs gcovr)" ON)
if(NOT DR_COVERAGE)
  return()
endif()
find_program(DR_GCOVR gcovr)
if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  dr_missing_tool_test(coverage coverage "the coverage test needs gcc and g++ (gcov's --coverage)")
  return()
endif()
if(NOT DR_GCOVR)
  dr_missing_tool_test(coverage coverage "the coverage test needs gcovr (Debian: gcovr; tools/ensure-deps.sh)")
  return()
endif()

set(_cov_bin ${CMAKE_BINARY_DIR}/coverage-gcc)
# The host code (tests, emulators, the simulated world) at -O1: quicker to build than -O2 and quick enough to run; the
# instrumented libraries add -O0 to it. The tests that run drtool run this build's (uninstrumented: not counted).
# The real captures are left out (DR_SHARED_DIR is a folder that does not exist), so that the figures are those of a
# fresh clone.
dr_add_second_build(dr_coverage_gcc
  BINARY_DIR ${_cov_bin}
  TARGET dr_coverage_all
  CMAKE_ARGS -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
             -DCMAKE_BUILD_TYPE=Coverage -DCMAKE_C_FLAGS=-O1 -DCMAKE_CXX_FLAGS=-O1
             -DCMAKE_EXE_LINKER_FLAGS=--coverage
             -DDR_COVERAGE_BUILD=ON -DDR_BUILD_AVR=OFF -DDR_TEST_DRTOOL=$<TARGET_FILE:drtool>
             -DDR_SHARED_DIR=${CMAKE_BINARY_DIR}/coverage-no-shared-dir)
add_dependencies(dr_coverage_gcc drtool)

add_test(NAME coverage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_coverage.sh ${_cov_bin} ${PROJECT_SOURCE_DIR}
                 ${DR_COVERAGE_MIN_LINES} ${DR_COVERAGE_MIN_BRANCHES})
# COST: among the longest tests, started early (CTest has no timings yet on a fresh clone)
set_tests_properties(coverage PROPERTIES LABELS coverage TIMEOUT 600 COST 5000)
