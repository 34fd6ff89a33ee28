#pragma once
// One function per granrt subcommand; each returns the exit status.
#include "cli.hpp"

namespace granrt::cmd {
int continuum(const cli::Args& a);
int channel(const cli::Args& a);
int dem(const cli::Args& a);
int stability(const cli::Args& a);
int map(const cli::Args& a);
int calibrate(const cli::Args& a);
int compare(const cli::Args& a);
int analyze(const cli::Args& a);
int apriori(const cli::Args& a);
int keys(const cli::Args& a);
}  // namespace granrt::cmd
