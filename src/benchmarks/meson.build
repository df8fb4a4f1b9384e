# Validation problems with known optima (docs/validation.md).
ro_sources += files(
  'abs_sine.c',
  'betts_huffman.c',
  'double_integrator.c',
  'hypersensitive.c',
  'min_time.c',
  'pattern.c',
  'registry.c',
  'solve.c',
  'study.c',
  'terminal_cost.c',
)
