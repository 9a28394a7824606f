# The analysis library (librocketgym_analysis): linearization, Sobol sensitivity (LAPACKE).
list(APPEND RG_ANALYSIS_SOURCES
  analysis/progress.c
  analysis/linrhs.c
  analysis/jacobian.c
  analysis/eigen.c
  analysis/linear_model.c
  analysis/compare.c
  analysis/saltelli.c
  analysis/sobol.c
  analysis/spearman.c
  analysis/sens_config.c
  analysis/sens_fly.c
  analysis/sens_run.c
  analysis/sens_write.c
)
