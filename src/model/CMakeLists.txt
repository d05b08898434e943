target_sources(zmpc PRIVATE problem.cpp kkt.cpp)
