# The plant: swing cylinder (eqs. 3-7), sensors, references and disturbances.
# It links the boundary types only: the physics knows no controller.
hydroarc_layer(model STATIC VERIFY
  SOURCES swing_cylinder.cpp signals.cpp sensors.cpp servo_plant.cpp servo_plant_checks.cpp
  LINK hydroarc::interface Eigen3::Eigen)
