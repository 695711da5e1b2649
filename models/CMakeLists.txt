# models/: the shipped RN-Net weights, installed where `rig rnnet` looks (<exe>/../share/rig/models).
install(FILES rnnet-v6-int8.rnm rnnet-v6-float.rnm DESTINATION share/rig/models)
