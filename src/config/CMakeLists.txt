# Scenario files (TOML), --set, the resolved config.toml and the key listing.
hydroarc_layer(config STATIC
  SOURCES config.cpp keys.cpp registry.cpp
  LINK hydroarc::sim
  PRIVATE_LINK tomlplusplus::tomlplusplus)
