// terrainfo: information-theoretic analysis of terrain visibility (docs/cli.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "core/error.h"
#include "core/progress.h"
#ifdef TERRAINFO_WITH_MPI
#include "mpi/session.h"
#endif

int main(int argc, char** argv) {
  using namespace terrainfo;
#ifdef TERRAINFO_WITH_MPI
  // Initialises MPI only when mpirun started us (docs/mpi.md); rank 0 speaks for the job.
  mpi::Session mpi_session(&argc, &argv);
  if (mpi::Rank() != 0) MuteWarnings(true);
#endif
  // One line per error; across several MPI ranks, a rank that fails stops the whole job.
  const auto fail = [](int code, const char* what) {
#ifdef TERRAINFO_WITH_MPI
    if (mpi::Size() > 1) mpi::AbortJob(what, code);
#endif
    std::fprintf(stderr, "terrainfo: error: %s\n", what);
    return code;
  };
  CLI::App app{"Terrainfo: which parts of a terrain carry shape information, seen from which views."};
  app.set_version_flag("--version", std::string("terrainfo ") + TERRAINFO_VERSION);
  app.require_subcommand(1);
  cli::Action action;
  cli::AddChannelCommand(app, action);
  cli::AddDemoCommand(app, action);
  cli::AddConvergeCommand(app, action);
  cli::AddViewsCommand(app, action);
  cli::AddBestviewsCommand(app, action);
  cli::AddEnhanceCommand(app, action);
  cli::AddRenderCommand(app, action);
  cli::AddReportCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "terrainfo: %s (see --help)\n", e.what());
    return kExitUsage;
  }
  try {
#ifdef TERRAINFO_WITH_MPI
    if (mpi::Size() > 1 && !app.got_subcommand("channel") && !app.got_subcommand("bestviews")) {
      throw InputError("across MPI ranks only channel and bestviews run; start the others "
                       "without mpirun (docs/mpi.md)");
    }
#endif
    return action();
  } catch (const InputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitFailure, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  }
}
