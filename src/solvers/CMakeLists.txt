target_sources(zmpc PRIVATE common.cpp schur.cpp active_set.cpp)
# Other solvers add their sources below, one line each.
target_sources(zmpc PRIVATE dense.cpp goldfarb_idnani.cpp)
target_sources(zmpc PRIVATE interior_point.cpp)
