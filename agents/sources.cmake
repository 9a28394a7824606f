# The agents library (librocketgym_agents): policies, evaluation, training.
list(APPEND RG_AGENTS_SOURCES
  agents/policy.c
  agents/codec.c
  agents/policy_io.c
  agents/policy_eval.c
  agents/eval_comm.c
  agents/recorded_schedules.c
)
list(APPEND RG_AGENTS_SOURCES
  agents/train_options.c
  agents/registry.c
  agents/slices.c
  agents/ars.c
  agents/tabular.c
  agents/fixed6.c
  agents/progress_log.c
  agents/rundir.c
  agents/train_settings.c
  agents/trainer.c
  agents/resume.c
)
