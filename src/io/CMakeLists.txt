target_sources(zmpc PRIVATE problem_json.cpp solve.cpp text.cpp)
