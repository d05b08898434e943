zmpc_add_test(test_schur test_schur.cpp)
zmpc_add_test(test_active_set test_active_set.cpp)
zmpc_add_test(test_interior_point test_interior_point.cpp)
# A separate executable: it replaces the global operator new to count allocations.
zmpc_add_test(test_no_allocation test_no_allocation.cpp)
zmpc_add_test(test_dense test_dense.cpp)
zmpc_add_test(test_active_set_footsteps test_active_set_footsteps.cpp)
zmpc_add_test(test_dense_footsteps test_dense_footsteps.cpp)
zmpc_add_test(test_interior_point_footsteps test_interior_point_footsteps.cpp)
