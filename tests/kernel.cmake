# The batch kernel against the scalar equations, and split over threads.
rg_cmocka(test_kernel SOURCES test_kernel.c TESTS
  kernel_matches_rg_integrate_and_the_pad_bit_for_bit_at_small_and_large_angles
  vec_is_bitwise_identical_at_1_to_4_threads_when_the_step_is_split
  sincosf_small_path_is_exact_and_within_4e_7_of_double
)
rg_sees(test_kernel PRIVATE env) # the batch kernel (env/batch.h, env/rhs.h) is what it tests
