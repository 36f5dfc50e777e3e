add_executable(bench_dynamics bench_drift.cpp)
target_link_libraries(bench_dynamics PRIVATE tidalfrag_dynamics)
target_compile_definitions(bench_dynamics PRIVATE TIDALFRAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
