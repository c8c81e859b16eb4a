#include "armcal/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <random>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/calibration/dataset.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/pipeline/stage_stamp.hpp"
#include "armcal/report/identification_report.hpp"
#include "stages.hpp"

namespace armcal {
namespace fs = std::filesystem;
using pipeline_detail::Context;
using pipeline_detail::StageRun;

const std::vector<std::string>& pipelineStageNames() {
  static const std::vector<std::string> names = {"camera",   "validate", "poses",    "fk",
                                                 "identify", "ik",       "estimate", "report"};
  return names;
}

namespace pipeline_detail {

void Context::checkCancelled() const {
  if (opt.cancelled && opt.cancelled()) {
    throw Error(
        "interrupted; finished stages are kept in " + (out / "stages").string() + " and a rerun resumes after them",
        ExitCode::kInterrupted);
  }
}

nlohmann::json toJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
nlohmann::json toJson(const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; }
Pose poseFromJson(const nlohmann::json& j, const std::string& what) {
  // Checked as a rigid transform, then taken bit for bit: the stage wrote it from a Pose, and the
  // later stages compute with exactly the pose the command line's path would (no re-orthonormalising).
  const Eigen::Matrix4d M = matrixFromRowMajor(j.get<std::vector<double>>(), what);
  (void)poseFromMatrix(M, what);
  Pose T = Pose::Identity();
  T.matrix() = M;
  return T;
}

}  // namespace pipeline_detail

namespace {

using StageFn = StageRun (*)(const Context&, const fs::path&);

struct StageDef {
  std::string name;
  StageFn run;
  std::vector<std::string> upstream;  // stages whose outputs this one reads
};

const std::vector<StageDef>& stageDefs() {
  using namespace pipeline_detail;
  static const std::vector<StageDef> defs = {
      {"camera", runCameraStage, {}},
      {"validate", runValidateStage, {"camera"}},
      {"poses", runPosesStage, {"camera"}},
      {"fk", runFkStage, {"poses"}},
      {"identify", runIdentifyStage, {"camera", "poses", "fk"}},
      {"ik", runIkStage, {"poses", "identify"}},
      {"estimate", runEstimateStage, {"camera", "poses", "identify"}},
      {"report", runReportStage, {"camera", "validate", "poses", "fk", "identify", "ik", "estimate"}},
  };
  return defs;
}

std::string isoNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// Loads the dataset, the map and the robot, and checks that they fit together.
void loadInputs(Context& c) {
  const RunConfig& cfg = c.cfg;
  c.dataset = loadDataset(cfg.dataset_dir);
  const std::string ds_file =
      (fs::is_directory(cfg.dataset_dir) ? cfg.dataset_dir / "dataset.yaml" : cfg.dataset_dir).string();
  if (c.dataset.samples.empty()) throw InputError(ds_file + ": field 'samples': the dataset has no samples");

  if (!cfg.map.empty()) {
    c.map_source = cfg.map;
  } else if (!c.dataset.map_file.empty() || c.dataset.target) {
    c.map_source = c.dataset.mapPath().string();  // a board's dataset: refused, naming it
  } else {
    throw InputError(cfg.file.string() + ": field 'map': missing, and " + ds_file + " names no map file");
  }
  c.map = markerMapFileOrPreset(c.map_source);
  if (!cfg.robot.empty()) {
    c.robot_source = cfg.robot;
  } else if (!c.dataset.robot_file.empty()) {
    c.robot_source = c.dataset.resolve(c.dataset.robot_file).string();
  } else {
    throw InputError(cfg.file.string() + ": field 'robot': missing, and " + ds_file + " names no robot file");
  }
  c.nominal = robotModelByName(c.robot_source);
  c.nominal.validate(c.robot_source);
  try {
    validateJointCount(c.dataset, static_cast<std::size_t>(c.nominal.dof()));
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the robot model " + c.robot_source + " has " +
                     std::to_string(c.nominal.dof()) + " joints)");
  }
  c.input_files.push_back(ds_file);
  if (!c.dataset.joints_csv.empty()) c.input_files.push_back(c.dataset.resolve(c.dataset.joints_csv));
  if (!c.dataset.truth_file.empty()) c.input_files.push_back(c.dataset.resolve(c.dataset.truth_file));
  for (std::size_t i = 0; i < c.dataset.samples.size(); ++i) {
    const fs::path img = c.dataset.resolve(c.dataset.samples[i].image);
    if (!fs::exists(img)) {
      throw InputError(ds_file + ": samples[" + std::to_string(i) + "] (" + c.dataset.samples[i].name +
                       "): image not found: " + img.string());
    }
    c.input_files.push_back(img);
  }
}

// The hash of what a stage reads.
std::string stageInputHash(const Context& c, const StageDef& def, const std::map<std::string, std::string>& outputs,
                           const std::string& dataset_hash) {
  StampHasher h;
  h.add("armcal.pipeline", "1").add("stage", def.name);
  for (const auto& up : def.upstream) h.add("upstream:" + up, outputs.at(up));
  const nlohmann::json& r = c.cfg.resolved;
  auto addFileOrName = [&](const std::string& what, const std::string& source) {
    if (fs::is_regular_file(source)) {
      h.addFile(source);
    } else {
      h.add(what, source);
    }
  };
  if (def.name == "camera") {
    h.add("camera", r.at("camera").dump());
    if (!c.cfg.camera.file.empty()) h.addFile(c.cfg.camera.file);
    for (const auto& f : c.cfg.camera.chessboard_images) h.addFile(f);
    if (!c.cfg.camera.truth_file.empty()) h.addFile(c.cfg.camera.truth_file);
  } else {
    addFileOrName("map", c.map_source);
    h.add("dataset", dataset_hash);
  }
  if (def.name == "validate") {
    h.add("validation", r.at("validation").dump());
    for (const auto& f : c.cfg.validation.images) h.addFile(f);
  }
  if (def.name == "fk" || def.name == "identify" || def.name == "ik" || def.name == "estimate") {
    addFileOrName("robot", c.robot_source);
  }
  // The identification file's format is part of the stage's key: a run made before version 3 wrote
  // hand_eye.yaml instead of identification.yaml, so its identify stage is not reused.
  if (def.name == "identify") {
    h.add("identification", r.at("identification").dump()).add("format", std::to_string(kIdentificationFormatVersion));
  }
  if (def.name == "ik") h.add("ik", r.at("ik").dump());
  if (def.name == "report") h.add("report", r.at("report").dump()).add("name", c.cfg.name);
  return h.hex();
}

// Removes temporary files an interrupted atomic write left (".<stem>.tmp-<pid>-<n><ext>").
void sweepTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->path().filename() == "stages") {
      it.disable_recursion_pending();
      continue;
    }
    const std::string name = it->path().filename().string();
    if (it->is_regular_file() && name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos) {
      fs::remove(it->path(), ec);
    }
  }
}

// Prepares the stages folder of a claimed run folder.
void prepareOutputFolder(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out / "stages", ec);
  if (!fs::is_directory(out / "stages")) throw InputError(out.string() + ": cannot create the output folder");
}

bool isRunId(const std::string& id) {
  return id.size() == 32 && std::all_of(id.begin(), id.end(),
                                        [](char ch) { return (ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f'); });
}

// The run id of `out`/run.json, or "" when it is not a valid run record of armcal's.
std::string runRecordId(const fs::path& out) {
  try {
    const nlohmann::json j = nlohmann::json::parse(readTextFile(out / "run.json"));
    if (!j.is_object() || j.value("format", "") != kRunFormat || j.value("format_version", 0) != 1) return "";
    const std::string id = j.value("run_id", "");
    return isRunId(id) ? id : "";
  } catch (const std::exception&) {
    return "";
  }
}

std::string newRunId() {
  std::random_device rd;
  std::string id;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) id += hex[rd() % 16];
  return id;
}

}  // namespace

std::string claimRunFolder(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out) && !fs::is_directory(out)) throw InputError(out.string() + ": exists and is not a folder");
  if (fs::is_directory(out) && !fs::is_empty(out, ec)) {
    const std::string id = runRecordId(out);
    if (id.empty()) {
      throw InputError(out.string() +
                       ": the folder is not empty and holds no armcal run record (run.json with "
                       "format armcal.run, format_version 1 and a run_id); nothing was written. Choose a new or "
                       "empty -o folder");
    }
    return id;
  }
  fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw InputError(out.string() + ": cannot create the output folder");
  nlohmann::json run = jsonDocument(kRunFormat, 1);
  const std::string id = newRunId();
  run["run_id"] = id;
  run["status"] = "new";
  writeJsonAtomically(out / "run.json", run, Overwrite::kRefuse);
  return id;
}

PipelineResult runPipeline(const RunConfig& config, const PipelineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& names = pipelineStageNames();
  if (!options.from.empty() && std::find(names.begin(), names.end(), options.from) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("--from " + options.from + ": unknown stage (stages: " + list + ")");
  }
  if (options.output_dir.empty()) throw InputError("no output folder given");
  Context c{config, options, fs::absolute(options.output_dir).lexically_normal(), {}, {}, {}, {}, {}, {}};
  loadInputs(c);
  const std::string run_id = claimRunFolder(c.out);
  prepareOutputFolder(c.out);

  c.log("hashing inputs (" + std::to_string(c.input_files.size()) + " dataset files)");
  StampHasher dh;
  for (const auto& f : c.input_files) dh.addFile(f);
  const std::string dataset_hash = dh.hex();

  nlohmann::json run = jsonDocument(kRunFormat, 1);
  run["run_id"] = run_id;
  run["config"] = config.resolved;
  run["config_file"] = config.file.string();
  run["started"] = isoNow();
  run["command_line"] = options.command_line;
  run["status"] = "running";
  writeJsonAtomically(c.out / "run.json", run, Overwrite::kAllow);

  PipelineResult result;
  std::map<std::string, std::string> outputs;  // stage → output hash
  bool forced = false;
  for (const StageDef& def : stageDefs()) {
    c.checkCancelled();
    if (def.name == options.from) forced = true;
    const fs::path dir = c.stageDir(def.name);
    const std::string input_hash = stageInputHash(c, def, outputs, dataset_hash);
    StageOutcome outcome;
    outcome.name = def.name;
    if (const int v = storedStampVersion(dir); v != 0 && v != kStageStampVersion && !forced && !options.force) {
      throw InputError(
          "stage '" + def.name + "': " + (dir / "stamp.json").string() + " is a stage record of version " +
          std::to_string(v) + ", made by another armcal (this one reads version " + std::to_string(kStageStampVersion) +
          ": the camera, validate, poses, identify, ik and estimate stages write the files of `armcal "
          "calibrate`, `validate`, `detect`, `identify`, `ik` and `estimate`, the fk stage fk_check.json, "
          "instead of result.json); its results are not read. Pass --force to recompute them, or choose another -o "
          "folder");
    }
    if (!forced && stampIsFresh(dir, input_hash)) {
      const auto stamp = readStageStamp(dir);
      outputs[def.name] = stamp->outputHash();
      outcome.skipped = true;
      outcome.summary = stamp->summary;
      c.log("[" + def.name + "] up to date, reused" + (outcome.summary.empty() ? "" : ": " + outcome.summary));
      result.stages.push_back(outcome);
      continue;
    }
    const auto old = readStageStamp(dir);
    if (old && !forced && !options.force) {
      throw InputError("stage '" + def.name + "': its inputs changed since the results in " + dir.string() +
                       " were made; pass --force to recompute them (or --from " + def.name +
                       "), or choose another -o folder");
    }
    // From here on the stage is incomplete until its new stamp: start from an empty folder (drops
    // an old stamp and whatever an interrupted attempt left behind).
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    if (def.name == "report") sweepTemporaries(c.out);
    c.log("[" + def.name + "] running");
    const auto ts = std::chrono::steady_clock::now();
    StageRun r = def.run(c, dir);
    c.checkCancelled();
    StageStamp stamp;
    stamp.stage = def.name;
    stamp.input_hash = input_hash;
    stamp.summary = r.summary;
    for (const auto& f : r.outputs) stamp.outputs[f] = hashFile(dir / f);
    writeStageStamp(dir, stamp);  // last: the stage is complete
    outputs[def.name] = stamp.outputHash();
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    outcome.summary = r.summary;
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.1f s", outcome.seconds);
    c.log("[" + def.name + "] done in " + secs + (r.summary.empty() ? "" : ": " + r.summary));
    result.stages.push_back(outcome);
  }
  result.report_html = c.out / "report.html";
  result.report_md = c.out / "report.md";
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run["status"] = "complete";
  run["finished"] = isoNow();
  run["stages"] = nlohmann::json::array();
  for (const auto& s : result.stages) {
    run["stages"].push_back({{"name", s.name}, {"skipped", s.skipped}, {"seconds", s.seconds}, {"summary", s.summary}});
  }
  writeJsonAtomically(c.out / "run.json", run, Overwrite::kAllow);
  return result;
}

}  // namespace armcal
