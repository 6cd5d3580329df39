# The application layer: run outputs, progress, tuning, comparison, thread pool.
hydroarc_layer(app STATIC
  SOURCES io/output.cpp io/progress.cpp eval/parallel.cpp eval/tuning.cpp eval/comparison.cpp
  LINK hydroarc::config Threads::Threads)
