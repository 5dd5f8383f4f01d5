// framesim: frame-based meshless simulation of heterogeneous deformable solids (command-line tool).
#include <cstdio>
#include <exception>
#include <memory>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/solve/blas_threads.hpp"
#include "run_command.hpp"
#include "validate_command.hpp"
#include "weights_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"framesim: frame-based elastic models of heterogeneous solids (Gilles, Faure et al. 2011)"};
  app.set_version_flag("--version", "framesim 0.1.0");
  app.require_subcommand(1);
  bool quiet = false;
  bool verbose = false;
  int threads = 0;
  app.add_flag("-q,--quiet", quiet, "only print warnings and errors");
  app.add_flag("-v,--verbose", verbose, "print debug messages");
  app.add_option("-j,--threads", threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "refuse work whose estimated memory (resident plus the next large allocation) exceeds this, e.g. "
                 "8G or 512M; without it, the machine's available memory is the limit");

  int exit_code = 1;
  framesim::cli::WeightsArguments weights;
  framesim::cli::add_weights_command(app, weights, exit_code);
  framesim::cli::RunArguments run;
  framesim::cli::add_run_command(app, run, exit_code);
  framesim::cli::ValidateArguments validate;
  framesim::cli::add_validate_command(app, validate, exit_code);

  std::unique_ptr<tbb::global_control> thread_limit;
  app.parse_complete_callback([&] {
    if (!max_memory.empty())
      framesim::set_memory_limit(framesim::parse_memory_size(max_memory, "--max-memory"));
    framesim::logger().set_level(quiet ? spdlog::level::warn : (verbose ? spdlog::level::debug : spdlog::level::info));
    if (threads > 0) {
      thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                           static_cast<std::size_t>(threads));
      framesim::solve::set_blas_threads(threads); // CHOLMOD's BLAS too, so that -j 1 means one thread
    }
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const framesim::InputError& e) {
    std::fprintf(stderr, "framesim: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "framesim: internal error: %s\n", e.what());
    return 3;
  }
  return exit_code;
}
