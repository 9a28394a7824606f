# The command-line tools' shared number parsers (apps/cli.c): one integer parser for every flag.
rg_cmocka(test_cli SOURCES test_cli.c TESTS
  cli_u64_takes_0_to_2_64_minus_1_and_nothing_else
  cli_long_checks_its_range_and_refuses_whitespace_and_plus
  cli_double_refuses_leading_whitespace_and_non_finite
)
rg_sees(test_cli PRIVATE apps)
target_link_libraries(test_cli PRIVATE rg_cli)
