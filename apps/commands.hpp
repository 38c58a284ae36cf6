// Command line: the subcommands of `decant`. Each takes the arguments after its name and
// returns the process exit code (0 ok, 1 internal failure, 2 bad input).
#pragma once

namespace decant::cli {

int simulate_command(int argc, char** argv);
int plugins_command(int argc, char** argv);
int run_skill_command(int argc, char** argv);
int ml_command(int argc, char** argv);
int render_command(int argc, char** argv);
int plan_command(int argc, char** argv);
int experiment_command(int argc, char** argv);
int study_command(int argc, char** argv);
int trade_off_command(int argc, char** argv);

}  // namespace decant::cli
