# The thread pool: every part once, a job's side work once beside the parts, a held-up worker's
# share run by the others, and the pace that picks the caller alone or the threads.
rg_cmocka(test_pool SOURCES test_pool.c TESTS
  pool_runs_every_part_once_with_part_0_on_the_caller
  pool_finishes_jobs_after_its_workers_went_to_sleep
  pool_runs_the_rest_of_a_held_up_workers_share_on_the_other_threads
  pool_runs_a_jobs_side_work_once_before_it_returns
  pool_runs_side_work_while_parts_are_still_in_progress
  pace_runs_a_job_on_the_caller_alone_when_a_worker_holds_it_up
  pace_runs_a_job_on_its_threads_when_they_are_faster
)
