// The `interphase` command line; see cli.hpp.
#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "bands_command.hpp"
#include "fields_command.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/version.hpp"
#include "interphase/kernels/kernel_isa.hpp"
#include "orient_command.hpp"
#include "run_scene.hpp"
#include "scene_loader.hpp"
#include "scene_reference.hpp"
#include "strain_command.hpp"
#include "sweep_command.hpp"

namespace interphase::cli {

namespace {
constexpr int exit_internal = 1;
constexpr int exit_input = 2;
constexpr int exit_unstable = 3;
}  // namespace

int interphase_main(int argc, char** argv) {
  CLI::App app{"interphase: a 2D discrete element engine for the interface shear test", "interphase"};
  app.set_version_flag("--version", std::string("interphase ") + version_string, "Print the version and exit");
  app.require_subcommand(1);
  app.failure_message(
      [](const CLI::App* a, const CLI::Error& e) { return "interphase: error: " + CLI::FailureMessage::simple(a, e); });

  std::string scene_file;
  std::vector<std::string> overrides;
  RunOptions options;
  std::string out_dir = options.out_dir.string();
  bool no_progress = false;

  CLI::App* run = app.add_subcommand("run", "Run a scene file and write its outputs to DIR");
  std::string resume_dir;
  double stop_at_mm = 0.0;
  bool no_figures = false;
  CLI::Option* scene_opt = run->add_option("SCENE", scene_file, "The scene file (TOML)");
  CLI::Option* resume_opt =
      run->add_option("--resume", resume_dir, "Finish the interrupted interface shear run in DIR from its checkpoint")
          ->type_name("DIR");
  scene_opt->excludes(resume_opt);
  CLI::Option* stop_opt = run->add_option("--stop-at", stop_at_mm,
                                          "Interface shear: stop at this shear displacement (mm), writing a checkpoint")
                              ->check(CLI::PositiveNumber);
  run->add_flag("--no-figures", no_figures, "Do not draw DIR/figures/");
  CLI::Option* out_opt = run->add_option(
      "--out", out_dir, "Output directory; with --resume, a new directory the run is forked into (see --set)");
  out_opt->capture_default_str();
  run->add_option("--set", overrides, "Override one key of the scene file, e.g. time.safety=0.1")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  run->add_option("--threads", options.threads, "Number of threads (default: OpenMP's choice)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  run->add_flag("--no-progress", no_progress, "Do not print a progress line on stderr");
  std::string kernel_isa_limit;
  std::vector<std::string> kernel_isa_names;
  for (const KernelIsa isa : all_kernel_isas) kernel_isa_names.emplace_back(kernel_isa_name(isa));
  run->add_option("--kernel-isa", kernel_isa_limit,
                  "Run the contact kernels with at most this instruction set (default: the best available)")
      ->check(CLI::IsMember(kernel_isa_names));
  std::string status_file;
  run->add_option(
         "--status-file", status_file,
         "Interface shear: keep the run's stage and shear displacement in FILE as JSON (for sweeps and schedulers)")
      ->type_name("FILE");

  OrientArgs orient_args;
  CLI::App* orient = add_orient_command(app, orient_args);
  StrainArgs strain_args;
  CLI::App* strain = add_strain_command(app, strain_args);
  FieldsArgs fields_args;
  CLI::App* fields = add_fields_command(app, fields_args);
  BandsArgs bands_args;
  CLI::App* bands = add_bands_command(app, bands_args);
  SweepArgs sweep_args;
  CLI::App* sweep = add_sweep_command(app, sweep_args);
  CLI::App* reference = app.add_subcommand("reference", "Print reference documentation generated from the program");
  reference->require_subcommand(1);
  CLI::App* scene_keys = reference->add_subcommand(
      "scene-keys", "Print every key of the scene and sweep files as Markdown (docs/reference/scene-keys.md)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : exit_input;
  }

  try {
    if (run->parsed()) {
      options.out_dir = out_dir;
      options.progress = !no_progress;
      options.figures = !no_figures;
      options.status_file = status_file;
      if (!kernel_isa_limit.empty()) {
        KernelIsa wanted = KernelIsa::baseline;
        for (const KernelIsa isa : all_kernel_isas)
          if (kernel_isa_limit == kernel_isa_name(isa)) wanted = isa;
        const KernelIsa got = limit_kernel_isa(wanted);
        if (got != wanted)
          std::cerr << "interphase: note: --kernel-isa " << kernel_isa_limit << ": the kernels run with "
                    << kernel_isa_name(got) << ", the best this build has on this processor\n";
      }
      if (stop_opt->count() > 0) options.stop_at = 1e-3 * stop_at_mm;
      if (resume_opt->count() > 0) {
        if (out_opt->count() > 0) return fork_interface_shear(resume_dir, overrides, options);
        if (!overrides.empty())
          throw InputError(
              "--resume: --set needs --out NEW: the run keeps the overrides it began with, and a fork into NEW may "
              "change its accuracy (interface_shear.safety, interface_shear.skin_d50) and its end "
              "(interface_shear.shear_displacement)");
        return resume_interface_shear(resume_dir, options);
      }
      if (scene_file.empty()) throw InputError("run: a SCENE file or --resume DIR is required");
      options.scene_file = scene_file;
      options.overrides = overrides;
      const scene::SceneSpec spec = load_scene(scene_file, overrides);
      return run_scene(spec, options);
    }
    if (orient->parsed()) return run_orient(orient_args, std::cout);
    if (strain->parsed()) return run_strain(strain_args, std::cout);
    if (fields->parsed()) return run_fields(fields_args, std::cout);
    if (bands->parsed()) return run_bands(bands_args, std::cout);
    if (sweep->parsed()) return run_sweep(sweep_args, std::cout);
    if (scene_keys->parsed()) {
      std::cout << scene_keys_markdown() << std::flush;
      return 0;
    }
    std::cerr << "interphase: error: no command given\n";
    return exit_input;
  } catch (const InputError& e) {
    std::cerr << "interphase: error: " << e.what() << '\n';
    return exit_input;
  } catch (const InstabilityError& e) {
    std::cerr << "interphase: error: " << e.what() << '\n';
    return exit_unstable;
  } catch (const std::exception& e) {
    std::cerr << "interphase: internal error: " << e.what() << '\n';
    return exit_internal;
  }
}

}  // namespace interphase::cli
