// `armcal run CONFIG.yaml`: the whole job — camera, map validation, poses, FK, identification, IK,
// joint estimation and the report — from one config file (docs/user_guide.md).
#include <memory>

#include "armcal/pipeline/pipeline.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "command.hpp"
#include "pipeline_cli.hpp"

namespace {

struct Options {
  std::string config;
  std::string output;
  bool force = false;
  std::string from;
};

int run(const Options& o) {
  const armcal::RunConfig cfg = armcal::loadRunConfig(o.config);
  const std::string out = o.output.empty() ? (cfg.folder / ("run-" + cfg.file.stem().string())).string() : o.output;
  std::string cmd = "armcal run " + o.config + " -o " + out + (o.force ? " --force" : "") +
                    (o.from.empty() ? "" : " --from " + o.from);
  const armcal::PipelineResult r =
      armcal::runPipeline(cfg, armcal::cli::terminalPipelineOptions(out, o.force, o.from, cmd));
  armcal::cli::printPipelineResult(r);
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "run", "Run the pipeline from one config: camera, map, poses, FK, identify, IK, estimate, report",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Stages, in order (each writes OUTPUT/stages/<stage>/ and a stamp; see docs/user_guide.md):\n"
          "  camera    calibrate from chessboard images (or use the config's camera file)\n"
          "  validate  the paper's Tables 1-3 on map images (or the dataset's images)\n"
          "  poses     camera pose in the map frame for every dataset sample (eq. 14)\n"
          "  fk        hand-eye initialisation; nominal FK camera position P vs measured P_c\n"
          "  identify  kinematic identification (DH, ee_T_cam, base_T_map) -> robot_calibrated.yaml\n"
          "  ik        all IK solutions of the calibrated model (Table 5 target, held-out poses)\n"
          "  estimate  joint angles from every image with the calibrated model vs the readings\n"
          "  report    OUTPUT/report.html (self-contained), report.md, tables/*.csv, report.xlsx\n"
          "A rerun reuses every stage whose inputs (files and options) are unchanged; --from STAGE\n"
          "recomputes from STAGE on. A stage whose inputs changed is refused unless --force.\n"
          "Interrupting (Ctrl-C, exit 130) keeps finished stages; a rerun resumes.\n\n"
          "Config format: docs/formats/run_config.md (paths relative to the config file).\n\n"
          "Examples:\n"
          "  armcal run examples/run_config.yaml -o out\n"
          "  armcal run capture/run.yaml -o out --from identify   # after editing identification options\n"
          "Exit codes: 0 ok, 2 bad input (message names file and field), 3 map/pattern not found,\n"
          "5 identification did not converge, 130 interrupted.");
      app.add_option("config", o->config, "Run config (YAML, format armcal.run_config)")->required();
      app.add_option("-o,--output", o->output, "Output folder (default: run-<config name> beside the config)");
      app.add_flag("--force", o->force, "Recompute stages whose inputs changed and overwrite their outputs");
      app.add_option("--from", o->from,
                     "Recompute from this stage on (camera, validate, poses, fk, identify, ik, estimate, report)");
      return [o]() { return run(*o); };
    },
    90);

}  // namespace
