# SPDX-License-Identifier: MIT
# drtool capture against drtool fw-sim --pty, end to end through a real pseudo-terminal (label: pty), and capture's own
# errors (pty.errors, no pty). Each scenario runs the firmware at a speed-up and takes one or two seconds; the checks
# compare bytes, not times, so a loaded machine makes them slower, not wrong.
foreach(scenario capture reset midstream midstream_baseline wrong_baud sigint terminal rx commands upload
                 upload_powercut_byte upload_powercut_cycle upload_powercut_end calibrated_run busy_port errors)
  add_test(NAME pty.${scenario}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pty_test.sh $<TARGET_FILE:drtool> ${scenario}
                   ${CMAKE_CURRENT_BINARY_DIR}/${scenario})
  set_tests_properties(pty.${scenario} PROPERTIES LABELS pty TIMEOUT 90 SKIP_REGULAR_EXPRESSION "SKIP:")
endforeach()
