# Command-line tests of the model commands (sourced by tests/cli.sh, which
# defines expect, ok, bad, $burrow, $src and runs in a scratch folder).
