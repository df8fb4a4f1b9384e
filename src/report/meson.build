# Report: JSON and CSV outputs, written atomically.
ro_sources += files(
  'design_report.c',
  'compare_report.c',
  'sim_csv.c',
)
