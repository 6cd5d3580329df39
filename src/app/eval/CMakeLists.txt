# Evaluation: the thread pool, the tuner, tuned files and profiles, compare.
hydroarc_layer(eval STATIC
  SOURCES parallel.cpp study.cpp tuning.cpp tuned_file.cpp comparison.cpp starting_gains.cpp profiles.cpp
  LINK hydroarc::outputs Threads::Threads)
