# The C library (libhydroarc_c.so): a controller and a plant behind opaque
# handles, created from TOML. Core, sim and config only: no tuner, no threads.
hydroarc_layer(c SHARED
  SOURCES hydroarc_c.cpp
  PRIVATE_LINK hydroarc::core hydroarc::sim hydroarc::config)
set_target_properties(hydroarc_c PROPERTIES C_VISIBILITY_PRESET default)
# The soname follows HYDROARC_C_ABI (hydroarc.h): a program linked against
# another revision of the structs finds no library instead of a wrong one.
set_target_properties(hydroarc_c PROPERTIES SOVERSION 2)
