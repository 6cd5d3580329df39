# The scenario tree, the sampled-data closed loop, the plant simulator and the
# factory that builds a scenario's controller.
hydroarc_layer(sim STATIC VERIFY
  SOURCES scenario.cpp closed_loop.cpp plant_simulator.cpp metrics.cpp controller_factory.cpp
          output_params.cpp
  LINK hydroarc::core hydroarc::model)
