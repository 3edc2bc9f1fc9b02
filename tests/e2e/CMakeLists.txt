# End-to-end: the `rhp` command as a user runs it, headless.

add_test(NAME e2e.demo_transcript COMMAND rhp demo --avatars 3 --seconds 20)
set_tests_properties(e2e.demo_transcript PROPERTIES
  # The scripted session: P1 walks and points at once (unified motion), and a
  # pointing symbol lands while spontaneous actions run.
  PASS_REGULAR_EXPRESSION "outward pointing\\(P1\\).*"
  FAIL_REGULAR_EXPRESSION "error|RHP_ASSERT")

add_test(NAME e2e.bench_runtime_json COMMAND rhp bench runtime --avatars 20 --min-time 0.05 --json)
set_tests_properties(e2e.bench_runtime_json PROPERTIES
  PASS_REGULAR_EXPRESSION "^\\{\"benchmark\":\"runtime\",\"avatars\":20,\"bones\":55,.*\"ns_per_avatar_frame\":[0-9.]+,\"allocs_per_frame\":0\\.000")

add_test(NAME e2e.unknown_command COMMAND rhp frobnicate)
set_tests_properties(e2e.unknown_command PROPERTIES WILL_FAIL TRUE)

add_test(NAME e2e.bench_bad_model COMMAND rhp bench runtime --avatars 2 --behavior /nonexistent/behavior.json)
set_tests_properties(e2e.bench_bad_model PROPERTIES
  PASS_REGULAR_EXPRESSION "/nonexistent/behavior.json")
