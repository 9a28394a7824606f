# Snapshots, partial resets, the vector step limit, the model's longest episode, linear policies
# from arrays: what the Python package's copies, pickles, reset_mask and max_episode_steps use.
rg_cmocka(test_snapshot SOURCES test_snapshot.c TESTS
  env_snapshot_restored_into_a_new_env_steps_identically
  vec_snapshot_of_env_i_restores_into_a_single_env_and_back
  snapshot_of_another_config_or_corrupt_bytes_is_refused
  vec_reset_some_resets_only_the_masked_envs
  vec_reset_some_continues_streams_and_refuses_never_reset_envs
  vec_max_steps_truncates_every_episode_at_the_limit
  model_max_steps_is_the_longest_horizon_sampled
  policy_linear_acts_as_its_weights_and_refuses_bad_values
)
