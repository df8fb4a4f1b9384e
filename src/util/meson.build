# Shared utilities: allocation, status strings, INI reading, CSC matrices.
ro_sources += files(
  'alloc.c',
  'csc.c',
  'fileio.c',
  'ini.c',
  'json_file.c',
  'outdir_lock.c',
  'process.c',
  'status.c',
  'version.c',
)
