vkg_add_cli_failure_test(cli_unknown_command REGEX "." ARGS no-such-command)
