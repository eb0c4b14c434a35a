/* The subcommands of the mscr tool. Each takes the arguments after its name and returns the process exit code:
 * 0 success, 1 the problem has no solution (the answer is still printed), 2 bad input (one line on stderr). */
#ifndef MSCR_TOOL_COMMANDS_H
#define MSCR_TOOL_COMMANDS_H

int mscr_cmd_shape(int argc, char **argv);
int mscr_cmd_contact(int argc, char **argv);
int mscr_cmd_score(int argc, char **argv);
int mscr_cmd_reach(int argc, char **argv);
int mscr_cmd_force(int argc, char **argv);
int mscr_cmd_equilibria(int argc, char **argv);
int mscr_cmd_design(int argc, char **argv);
int mscr_cmd_plot(int argc, char **argv);
int mscr_cmd_workspace(int argc, char **argv);
int mscr_cmd_certify(int argc, char **argv);
int mscr_cmd_path(int argc, char **argv);

#endif /* MSCR_TOOL_COMMANDS_H */
