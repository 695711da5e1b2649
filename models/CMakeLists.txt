# models/: the shipped RN-Net weights, installed where `rig rnnet` looks (<exe>/../share/rig/models).
install(FILES rnnet-v5-int8.rnm rnnet-v5-float.rnm DESTINATION share/rig/models)
