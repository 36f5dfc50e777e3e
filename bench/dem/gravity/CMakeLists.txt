# Gravity cost and accuracy table: bench_gravity [threads] [repetitions]
add_executable(bench_gravity bench_gravity.cpp)
target_link_libraries(bench_gravity PRIVATE tidalfrag_gravity)
