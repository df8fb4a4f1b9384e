# The command-line tool: a client of the public API (include/ only, linked with the
# shared librailopt); no logic of its own.
# Subcommands come from commands.def: CLI_COMMAND(name, ...) lives in cmd_<name>.c.
fs = import('fs')
cli_sources = files('main.c', 'cli.c', 'watchdog.c', 'solve_multistart.c')
foreach line : fs.read('commands.def').split('\n')
  if line.startswith('CLI_COMMAND(')
    cli_sources += files('cmd_' + line.substring(12).split(',')[0].strip() + '.c')
  endif
endforeach

railopt_exe = executable('railopt', cli_sources,
  dependencies: [railopt_dep, cjson_dep, m_dep, thread_dep],
  implicit_include_directories: false,
  install: true)
