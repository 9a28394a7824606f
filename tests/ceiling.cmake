# The ceiling: a true upper bound on any policy's altitude gain, beside the vertical-flight bound.
rg_cmocka(test_ceiling SOURCES test_ceiling.c TESTS
  no_policy_gains_more_than_the_ceiling_over_thousands_of_episodes
  ceiling_is_the_vertical_bound_when_only_axial_engines_fire
)
