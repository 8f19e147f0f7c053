vkg_add_cli_failure_test(cli_unknown_command CODE 2 REGEX "." ARGS no-such-command)
vkg_add_cli_failure_test(cli_devices_no_such_device
  REGEX "VKG_DEVICE=nosuchdevice matches no Vulkan device" ENV VKG_DEVICE=nosuchdevice ARGS devices)
vkg_add_cli_failure_test(cli_conformance_no_match REGEX "no conformance case matches"
  ARGS conformance --filter no-such-kernel)
add_test(NAME cli_profile_table COMMAND vkgesture --profile conformance --filter fill)
set_tests_properties(cli_profile_table PROPERTIES PASS_REGULAR_EXPRESSION "GPU time by dispatch.*\nfill +14 ")
add_test(NAME cli_devices_lists_the_chosen_device COMMAND vkgesture devices)
set_tests_properties(cli_devices_lists_the_chosen_device PROPERTIES PASS_REGULAR_EXPRESSION "\\* [0-9]+: .*chosen: [0-9]+ ")

# Output safety and hostile inputs through the whole command line (exit 2, one line).
vkg_add_test(hostile_cli_test SOURCES hostile_cli_test.cpp LIBS vkg_body vkg_io)
target_compile_definitions(hostile_cli_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(hostile_cli_test vkgesture)

# bench: one table as JSON (each row with its baseline and ratio), and --quick's own choice.
# vkgesture's GEMM rows stand alone (no Eigen in the product); vkgesture-baselines sets Eigen
# beside them.
add_test(NAME cli_bench_json COMMAND vkgesture bench --json --filter "gemm/.*256" --min-time 0.01)
set_tests_properties(cli_bench_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"baseline\": null,\n *\"baseline_label\": \"\",\n *\"baseline_note\": \"\",\n *\"ratio\": null,\n *\"row\": \"gemm 256\\^3\",\n *\"unit\": \"GFLOP/s\",\n *\"value\": [0-9.e+-]+"
  FAIL_REGULAR_EXPRESSION "eigen")
# Every table names the machine its ratios hold on: the host CPU, what lavapipe targets, its
# settings and the tile profile.
add_test(NAME cli_bench_json_machine COMMAND vkgesture bench --json --filter "gemm/.*256\\^3/"
                                            --min-time 0.01)
set_tests_properties(cli_bench_json_machine PROPERTIES ENVIRONMENT "LP_NUM_THREADS=1"
  PASS_REGULAR_EXPRESSION
  "\"host_cpu\": {\n *\"lavapipe_settings\": \"LP_NUM_THREADS=1\",\n *\"lavapipe_targets\": \"[A-Z0-9.-]+\",\n *\"model\": \"[^\"]+\",\n *\"vector_extensions\": \\[.*\"tile_profile\": \"[a-z0-9-]+\"")
# devices lists the tile profiles VKG_TILE_PROFILE may name (what tools/measure-tile-profiles.sh
# reads), and an unknown name is refused with them.
add_test(NAME cli_devices_tile_profiles COMMAND vkgesture devices)
set_tests_properties(cli_devices_tile_profiles PROPERTIES PASS_REGULAR_EXPRESSION
  "\ntile profiles \\(VKG_TILE_PROFILE=<name> forces one\\): gpu lavapipe-avx512 lavapipe-avx2 ")
vkg_add_cli_failure_test(cli_devices_unknown_tile_profile
  REGEX "VKG_TILE_PROFILE=bogus names no tile profile; the profiles are gpu, " ARGS devices
  ENV VKG_TILE_PROFILE=bogus)
add_test(NAME cli_baselines_json
         COMMAND vkgesture-baselines --json --filter "gemm/.*256" --min-time 0.01)
set_tests_properties(cli_baselines_json PROPERTIES PASS_REGULAR_EXPRESSION
  "\"baseline\": [0-9.e+-]+,\n *\"baseline_label\": \"gemm/eigen/256\\^3\",\n *\"baseline_note\": \"[^\"]*\",\n *\"ratio\": [0-9.e+-]+,\n *\"row\": \"gemm 256\\^3\"")
vkg_add_cli_failure_test(cli_bench_quick_and_filter CODE 2 REGEX "--filter or --quick"
  ARGS bench --quick --filter gemm)

# chart: CSV columns to a PNG; a missing column or a non-number is a clear error.
add_test(NAME cli_chart_scatter COMMAND vkgesture chart --csv ${CMAKE_CURRENT_SOURCE_DIR}/data/sigma.csv
  --x seams --y pairwise --series start --markers --title "noise study" --out chart_scatter.png)
set_tests_properties(cli_chart_scatter PROPERTIES PASS_REGULAR_EXPRESSION
  "chart_scatter.png: 2 series from .*sigma.csv")
vkg_add_cli_failure_test(cli_chart_no_column CODE 2 REGEX "sigma.csv: no column 'diversity' in its header"
  ARGS chart --csv ${CMAKE_CURRENT_SOURCE_DIR}/data/sigma.csv --x sigma --y diversity --out chart_bad.png)
vkg_add_cli_failure_test(cli_chart_not_a_number CODE 2 REGEX "not_a_number.csv: line 2: 'abc' is not a finite number"
  ARGS chart --csv ${CMAKE_CURRENT_SOURCE_DIR}/data/not_a_number.csv --x sigma --y pairwise --out chart_bad.png)

# The command line walked as it is built: file roles, output checks and finite floats for every
# command and option (tools/app.h, tools/file_options.h).
vkg_add_test(command_line_test SOURCES command_line_test.cpp LIBS vkg_cli)
target_compile_definitions(command_line_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(command_line_test vkgesture)

# SIGINT/SIGTERM/SIGHUP in every long command: exit 128 + N, no temporary file anywhere, train
# resumable.
vkg_add_test(interrupt_test SOURCES interrupt_test.cpp LIBS vkg_io)
target_compile_definitions(interrupt_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(interrupt_test vkgesture)

# GPU faults (VKG_FAULT) and a vanished output folder while commands work: non-zero, one line,
# the previous files intact, nothing partial.
vkg_add_test(fault_test SOURCES fault_test.cpp LIBS vkg_io)
target_compile_definitions(fault_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(fault_test vkgesture)

# train, generate, render, fit and speak byte for byte run to run and across LP_NUM_THREADS.
vkg_add_test(determinism_test SOURCES determinism_test.cpp LIBS vkg_io)
target_compile_definitions(determinism_test PRIVATE VKGESTURE_BINARY="$<TARGET_FILE:vkgesture>")
add_dependencies(determinism_test vkgesture)
