/* railopt: command-line entry point; dispatches to the subcommands of commands.def. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "railopt/version.h"

const cli_command cli_commands[] = {
#define CLI_COMMAND(name, summary) {#name, summary, cli_cmd_##name},
#include "commands.def"
#undef CLI_COMMAND
    {NULL, NULL, NULL},
};

static void usage(FILE *out)
{
  fprintf(out, "usage: railopt <command> [options]   (railopt <command> --help for details)\n\n"
               "Optimum railway transition curves (docs/cli.md).  Commands:\n");
  for (const cli_command *c = cli_commands; c->name; c++)
    fprintf(out, "  %-10s %s\n", c->name, c->summary);
  fprintf(out, "\nExit status: 0 ok, 1 solve or simulation failed or did not converge,\n"
               "2 bad input or usage, 3 input/output or internal error.\n");
}

/* Exit code rc of command cmd, or 3 when its standard output could not be written
 * (a full disk, `> /dev/full`): a report that did not arrive is an I/O error. */
static int finish_stdout(const char *cmd, int rc)
{
  if (fflush(stdout) == 0 && !ferror(stdout)) return rc;
  fprintf(stderr, "railopt %s: standard output: write failed\n", cmd);
  return CLI_EXIT_ERROR;
}

int main(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
    usage(stdout);
    return CLI_EXIT_OK;
  }
  if (strcmp(cmd, "--version") == 0) {
    printf("railopt %s\n", ro_version());
    return CLI_EXIT_OK;
  }
  for (const cli_command *c = cli_commands; c->name; c++)
    if (strcmp(c->name, cmd) == 0) return finish_stdout(cmd, c->run(argc - 1, argv + 1));
  fprintf(stderr, "railopt: unknown command '%s' (see 'railopt --help')\n", cmd);
  return CLI_EXIT_USAGE;
}
