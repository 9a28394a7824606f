# The batch kernel against the scalar equations, and the pool that splits its work.
rg_cmocka(test_kernel SOURCES test_kernel.c TESTS
  kernel_matches_rg_integrate_and_the_pad_bit_for_bit_at_small_and_large_angles
  vec_is_bitwise_identical_at_1_to_4_threads_when_the_step_is_split
  pool_runs_every_part_once_with_part_0_on_the_caller
  pool_finishes_jobs_after_its_workers_went_to_sleep
)
rg_sees(test_kernel PRIVATE env) # the batch kernel (env/batch.h, env/rhs.h) is what it tests
