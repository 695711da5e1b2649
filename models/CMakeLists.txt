# models/: the shipped RN-Net weights, installed where `rig rnnet` looks (<exe>/../share/rig/models).
install(FILES rnnet-v3-int8.rnm rnnet-v3-float.rnm DESTINATION share/rig/models)
