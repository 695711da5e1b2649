# pipeline/: pure computation on images and point clouds, one folder per stage.
add_subdirectory(core)
add_subdirectory(envlight)
add_subdirectory(depth)
add_subdirectory(insert)
add_subdirectory(rnnet)
add_subdirectory(shading)
add_subdirectory(refine)
add_subdirectory(process)
