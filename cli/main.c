/* main.c -- the `durer` command: dispatch to render, cast and info. */
#include "cli.h"
#include "image.h"

#include <stdio.h>
#include <string.h>

static const char usage[] = "usage: durer COMMAND [options]\n"
                            "\n"
                            "durer is a ray caster for the MIT 6.837 course's scene files.\n"
                            "\n"
                            "commands:\n"
                            "  render SCENE [-o OUT]   render the scene's camera to an image\n"
                            "  cast SCENE < rays       answer rays read from stdin, one line each\n"
                            "  info SCENE              what the scene holds, numbered as cast numbers it\n"
                            "  merge -o OUT TILE...    put the tiles of --pixelbounds renders together\n"
                            "\n"
                            "  durer COMMAND --help    the options of a command\n"
                            "  durer --help            this help\n"
                            "  durer --version         version and the image formats built in\n"
                            "\n"
                            "SCENE - reads the scene from standard input (render, info).  Options take\n"
                            "their value as --name VALUE or --name=VALUE; -- ends the options.\n"
                            "Scene warnings are printed on stderr as \"warning: ...\".\n"
                            "\n" CLI_EXIT_HELP;

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*run)(int argc, char **argv);
    } commands[] = {{"render", cli_render}, {"cast", cli_cast}, {"info", cli_info}, {"merge", cli_merge}};
    const char *command;
    size_t k;
    if (argc < 2) {
        fputs(usage, stderr);
        return CLI_EXIT_USAGE;
    }
    command = argv[1];
    if (strcmp(command, "-h") == 0 || strcmp(command, "--help") == 0 || strcmp(command, "help") == 0) {
        fputs(usage, stdout);
        return CLI_EXIT_OK;
    }
    if (strcmp(command, "--version") == 0 || strcmp(command, "-V") == 0) {
        char formats[128];
        printf("durer %s (library %s; image formats: %s)\n", DURER_VERSION_STRING, durer_version(),
               image_format_list(formats, sizeof formats, "", " ", " ", 1));
        return CLI_EXIT_OK;
    }
    for (k = 0; k < sizeof commands / sizeof commands[0]; k++)
        if (strcmp(command, commands[k].name) == 0) return commands[k].run(argc - 1, argv + 1);
    cli_error("unknown command '%s' (see durer --help)", command);
    return CLI_EXIT_USAGE;
}
