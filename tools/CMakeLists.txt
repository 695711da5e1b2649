# tools/: the `rig` command line and the libraries behind its subcommands, and benchmarks.
add_subdirectory(cli)
add_subdirectory(eval)
add_subdirectory(synth)
add_subdirectory(envlight)
add_subdirectory(rig)
if(RIG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
