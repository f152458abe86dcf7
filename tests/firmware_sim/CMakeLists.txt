# SPDX-License-Identifier: MIT
# The firmware in the loop (label: firmware_sim).
add_executable(test_firmware_world test_firmware_world.cpp)
target_link_libraries(test_firmware_world PRIVATE firmware_sim GTest::gtest_main)
dr_test_uses_drtool(test_firmware_world DRTOOL_PATH)
gtest_discover_tests(test_firmware_world PROPERTIES LABELS firmware_sim DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The serial line model of fw-sim --pty.
add_executable(test_uart_line test_uart_line.cpp)
target_link_libraries(test_uart_line PRIVATE firmware_sim GTest::gtest_main)
target_compile_options(test_uart_line PRIVATE ${DR_CXX_WARNINGS})
gtest_discover_tests(test_uart_line PROPERTIES LABELS "firmware_sim" DISCOVERY_TIMEOUT 60)
# The serial commands against the firmware in the simulated world.
add_executable(test_serial_commands test_serial_commands.cpp)
target_link_libraries(test_serial_commands PRIVATE firmware_sim GTest::gtest_main)
target_compile_options(test_serial_commands PRIVATE ${DR_CXX_WARNINGS})
gtest_discover_tests(test_serial_commands PROPERTIES LABELS "firmware_sim" DISCOVERY_TIMEOUT 60)
# The calibration store: the 25LC256 model, power cuts at every byte and moment of a write, reboots, and uploads while
# the robot drives.
add_executable(test_calibration_store test_calibration_store.cpp)
target_link_libraries(test_calibration_store PRIVATE firmware_sim GTest::gtest_main)
target_compile_options(test_calibration_store PRIVATE ${DR_CXX_WARNINGS})
gtest_discover_tests(test_calibration_store PROPERTIES LABELS "firmware_sim" DISCOVERY_TIMEOUT 60)
