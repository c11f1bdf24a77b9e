"""One module per `phri-demo` subcommand; `add_arguments` must import nothing heavy."""
