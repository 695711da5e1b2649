# tools/: the `rig` command line and the libraries behind its subcommands.
add_subdirectory(cli)
add_subdirectory(rig)
