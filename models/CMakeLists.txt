# models/: the shipped RN-Net weights, installed where `rig rnnet` looks (<exe>/../share/rig/models).
# The names come from cmake/ShippedModels.cmake.
install(FILES ${RIG_SHIPPED_INT8_MODEL} ${RIG_SHIPPED_FLOAT_MODEL} DESTINATION share/rig/models)
