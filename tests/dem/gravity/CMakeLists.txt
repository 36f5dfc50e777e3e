# Self-gravity: pair kernel (unit), direct sum and Barnes-Hut tree (physics); about
# 3 s in all on 2 cores. One label per executable: tidalfrag_test passes LABELS
# through gtest_discover_tests PROPERTIES, where a two-item list keeps only the first.
tidalfrag_test(NAME test_gravity_kernel
  SOURCES test_softened_kernel.cpp
  LIBS tidalfrag_gravity
  LABELS unit
  TIMEOUT 60)
tidalfrag_test(NAME test_gravity
  SOURCES test_direct_gravity.cpp test_tree_gravity.cpp
  LIBS tidalfrag_gravity
  LABELS physics
  TIMEOUT 120)
