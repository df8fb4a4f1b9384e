# Report: JSON and CSV outputs, written atomically; sweep reports.
ro_sources += files(
  'design_report.c',
  'classify.c',
  'compare_report.c',
  'sim_csv.c',
  'sim_json.c',
  'json_util.c',
  'plot_run.c',
  'plot_solve.c',
  'plot_sweep.c',
  'problem_summary.c',
  'route_csv.c',
  'sweep_collect.c',
  'sweep_md.c',
  'sweep_record.c',
  'sweep_report.c',
  'sweep_rows.c',
)
