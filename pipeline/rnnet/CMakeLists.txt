# rig_rnnet: the RN-Net inference runtime (float reference and int8 fixed point), model file,
# quantizer. SIMD kernels are separate translation units compiled for their ISA and chosen at
# run time; the scalar kernel is always built.
add_library(rig_rnnet
  conv.cpp
  crc32.cpp
  depth_normals.cpp
  graph.cpp
  image_detail.cpp
  int8_kernel.cpp
  kernel_scalar.cpp
  model.cpp
  model_file.cpp
  ops.cpp
  quantize.cpp
  run_mirrored.cpp
  run_scaled.cpp
  tensor.cpp
  thread_pool.cpp
)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(rig_rnnet PRIVATE kernel_avx2.cpp kernel_avx512.cpp)
  set_source_files_properties(kernel_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(kernel_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512vnni")
  target_compile_definitions(rig_rnnet PRIVATE RIG_RNNET_HAVE_X86_KERNELS)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  target_sources(rig_rnnet PRIVATE kernel_neon.cpp kernel_neon_dot.cpp neon_requantize.cpp)
  set_source_files_properties(kernel_neon_dot.cpp PROPERTIES COMPILE_OPTIONS "-march=armv8.2-a+dotprod")
endif()
target_link_libraries(rig_rnnet PUBLIC rig_core Threads::Threads PRIVATE nlohmann_json::nlohmann_json)

# rig_rnnet_shipped: finding the shipped model files (named in cmake/ShippedModels.cmake) at run
# time; rig, rigd and the benchmarks share it.
add_library(rig_rnnet_shipped shipped_model.cpp)
target_link_libraries(rig_rnnet_shipped PUBLIC rig_shipped_models PRIVATE rig_core)
