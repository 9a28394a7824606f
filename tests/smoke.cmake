rg_cmocka(test_smoke SOURCES test_smoke.c TESTS
  version_matches_header
  every_builtin_config_loads
  every_ladder_rung_is_a_distinct_builtin_config_that_loads
)
