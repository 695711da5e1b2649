# Google Benchmark programs (not run by ctest): build with `ninja benchmarks`, run each binary.
add_custom_target(benchmarks)
function(rig_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    RIG_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
  add_dependencies(benchmarks ${name})
endfunction()

# One line per benchmark program:
rig_add_benchmark(envlight_bench SOURCES envlight_bench.cpp LIBS rig_envlight)
rig_add_benchmark(rnnet_bench SOURCES rnnet_bench.cpp LIBS rig_rnnet rig_rnnet_shipped opencv_dnn)
target_compile_definitions(rnnet_bench PRIVATE RIG_BINARY_DIR="${CMAKE_BINARY_DIR}" RIG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
rig_add_benchmark(depth_bench SOURCES depth_bench.cpp ../../tests/depth/synthetic_pair.cpp LIBS rig_depth)
rig_add_benchmark(drivers_bench SOURCES drivers_bench.cpp ../../tests/drivers/hevc_test_clip.cpp LIBS rig_drivers_fake rig_drivers_gear360 rig_drivers_hevc rig_drivers_v4l2 opencv_imgproc PkgConfig::LIBAV)
rig_add_benchmark(shading_bench SOURCES shading_bench.cpp LIBS rig_shading rig_refine)
rig_add_benchmark(process_bench SOURCES process_bench.cpp LIBS rig_process)
rig_add_benchmark(color_bench SOURCES color_bench.cpp LIBS rig_core)
rig_add_benchmark(image_detail_bench SOURCES image_detail_bench.cpp LIBS rig_rnnet)
rig_add_benchmark(normals_bench SOURCES normals_bench.cpp LIBS rig_normals rig_core)
target_link_libraries(process_bench PRIVATE rig_rnnet_shipped)
rig_add_benchmark(storage_bench SOURCES storage_bench.cpp LIBS rig_storage)
