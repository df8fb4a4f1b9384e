# NLP: the generic sparse NLP, the Ipopt adapter, KKT and derivative checks.
ro_sources += files(
  'deriv_check.c',
  'elastic.c',
  'guard.c',
  'ipopt_solve.c',
  'kkt.c',
  'sens_diff.c',
  'sens_kkt.c',
  'settings.c',
  'snapshot.c',
)
