/* The subcommands of the mscr tool. Each takes its name (for its error lines) and the arguments after it and returns
 * the process exit code: 0 success, 1 the problem has no solution (the answer is still printed), 2 bad input (one line
 * on stderr). */
#ifndef TOOL_COMMANDS_H
#define TOOL_COMMANDS_H

int cmd_shape(const char *cmd, int argc, char **argv);
int cmd_contact(const char *cmd, int argc, char **argv);
int cmd_score(const char *cmd, int argc, char **argv);
int cmd_reach(const char *cmd, int argc, char **argv);
int cmd_force(const char *cmd, int argc, char **argv);
int cmd_equilibria(const char *cmd, int argc, char **argv);
int cmd_design(const char *cmd, int argc, char **argv);
int cmd_plot(const char *cmd, int argc, char **argv);
int cmd_workspace(const char *cmd, int argc, char **argv);
int cmd_certify(const char *cmd, int argc, char **argv);
int cmd_path(const char *cmd, int argc, char **argv);
int cmd_currents(const char *cmd, int argc, char **argv);
int cmd_field(const char *cmd, int argc, char **argv);

#endif /* TOOL_COMMANDS_H */
