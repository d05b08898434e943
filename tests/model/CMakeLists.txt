zmpc_add_test(test_model test_problem.cpp test_kkt.cpp)
