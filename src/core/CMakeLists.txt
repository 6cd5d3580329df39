# What an embedded target links: networks, observer, controllers. No toml++,
# no threads, no file I/O (tests/install_test.sh checks the installed link
# interface; tests/layering/ probes the include boundaries).
hydroarc_layer(core STATIC VERIFY
  SOURCES
    nn/rbf_network.cpp
    estimation/high_gain_observer.cpp
    control/controller.cpp
    control/measurement_guard.cpp
    control/nominal_model.cpp
    control/nnarc.cpp
    control/nnarc_state.cpp
    control/pid.cpp
    control/arc.cpp
    control/nnarc_dc.cpp
  LINK hydroarc::interface Eigen3::Eigen)
