vkg_add_cli_failure_test(cli_unknown_command REGEX "." ARGS no-such-command)
vkg_add_cli_failure_test(cli_devices_no_such_device
  REGEX "VKG_DEVICE=nosuchdevice matches no Vulkan device" ENV VKG_DEVICE=nosuchdevice ARGS devices)
vkg_add_cli_failure_test(cli_conformance_no_match REGEX "no conformance case matches"
  ARGS conformance --filter no-such-kernel)
