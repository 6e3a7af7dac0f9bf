// terrainfo: information-theoretic analysis of terrain visibility (docs/cli.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "src/channel/rasterizer.h"
#include "src/cli/commands.h"
#include "src/cli/field_flags.h"
#include "src/core/error.h"
#include "src/core/progress.h"
#include "src/engines/engine_select.h"
#include "terrainfo_build_info.h"
#ifdef TERRAINFO_WITH_MPI
#include "src/mpi/session.h"
#endif

namespace {
// terrainfo --version: the version, the revision built from, and what this build holds.
std::string VersionText() {
  using namespace terrainfo;
  std::string v =
      std::string("terrainfo ") + TERRAINFO_VERSION + " (git " + TERRAINFO_GIT_REVISION + ")\n";
  v += "engines: raster, " + EngineLibraries() + "\n";
#ifdef TERRAINFO_WITH_MPI
  v += "MPI: yes\n";
#else
  v += "MPI: no (configure with -DTERRAINFO_MPI=ON)\n";
#endif
  if (VectorKernelsCompiled()) {
    v += std::string("AVX-512 kernels: yes (this CPU: ") +
         (VectorSamplesAvailable() ? "yes" : "no, scalar path") + ")";
  } else {
    v += "AVX-512 kernels: no (not an x86-64 build)";
  }
  return v;
}
}  // namespace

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
  // Library messages name options by field; on the command line they are the flags.
  SetOptionNamer(&cli::FlagOfField);
  CLI::App app{
      "Terrainfo: which parts of a terrain carry shape information, seen from which views."};
  app.set_version_flag("--version", std::function<std::string()>(VersionText),
                       "Print the version, the git revision and the features of this build");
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
  cli::AddTilesCommand(app, action);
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
      throw InputError(
          "across MPI ranks only channel and bestviews run; start the others "
          "without mpirun (docs/mpi.md)");
    }
#endif
    return action();
  } catch (const FieldError& e) {
    return fail(kExitBadInput, cli::ReportedMessage(e).c_str());
  } catch (const InputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitFailure, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitFailure, e.what());
  }
}
