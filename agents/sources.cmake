# The agents library (librocketgym_agents): policies, evaluation, training.
list(APPEND RG_AGENTS_SOURCES
  agents/policy.c
  agents/codec.c
  agents/policy_io.c
  agents/evaluate.c
  agents/schedules.c
)
list(APPEND RG_AGENTS_SOURCES
  agents/ars.c
  agents/tabular.c
  agents/trainer.c
  agents/resume.c
)
