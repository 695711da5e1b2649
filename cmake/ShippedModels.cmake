# The RN-Net model files that ship (models/), named once here: the install rule, rig, rigd, the
# packaged rigd.conf, the tests and the benchmarks all take the names from these variables, so
# shipping a new model is a change of this file and of the files in models/.
set(RIG_SHIPPED_MODEL_VERSION v9)
set(RIG_SHIPPED_INT8_MODEL "rnnet-${RIG_SHIPPED_MODEL_VERSION}-int8.rnm")
set(RIG_SHIPPED_FLOAT_MODEL "rnnet-${RIG_SHIPPED_MODEL_VERSION}-float.rnm")
set(RIG_MODELS_SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}/../models")
cmake_path(NORMAL_PATH RIG_MODELS_SOURCE_DIR)

foreach(model IN ITEMS ${RIG_SHIPPED_INT8_MODEL} ${RIG_SHIPPED_FLOAT_MODEL})
  if(NOT EXISTS "${RIG_MODELS_SOURCE_DIR}/${model}")
    message(FATAL_ERROR "cmake/ShippedModels.cmake names ${model}, which is not in ${RIG_MODELS_SOURCE_DIR}")
  endif()
endforeach()

# Link this to compile with RIG_MODELS_DIR (the source tree's models/, the fallback when no
# installed copy is found) and the two file names as string macros.
add_library(rig_shipped_models INTERFACE)
target_compile_definitions(rig_shipped_models INTERFACE
  RIG_MODELS_DIR="${RIG_MODELS_SOURCE_DIR}"
  RIG_SHIPPED_INT8_MODEL="${RIG_SHIPPED_INT8_MODEL}"
  RIG_SHIPPED_FLOAT_MODEL="${RIG_SHIPPED_FLOAT_MODEL}")
