# The manual's commands marked <!-- docs-test --> (README.md, docs/*.md), run as written
# against the binary under test: a documented command that breaks fails the suite.
if(TARGET tidalfrag)
  add_test(NAME docs.commands
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:tidalfrag>)
  set_tests_properties(docs.commands PROPERTIES LABELS physics TIMEOUT 900)
  # The runner itself: a marked block with a failing command must fail it, naming file:line.
  add_test(NAME docs.runner_reports_a_broken_command
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner_self_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_commands.py
            $<TARGET_FILE:tidalfrag>)
  set_tests_properties(docs.runner_reports_a_broken_command PROPERTIES LABELS unit TIMEOUT 60)
endif()
