# models/: the shipped RN-Net weights, installed where `rig rnnet` looks (<exe>/../share/rig/models).
install(FILES rnnet-v4-int8.rnm rnnet-v4-float.rnm DESTINATION share/rig/models)
