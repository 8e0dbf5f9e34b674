// histvs study compare | merge: Monte-Carlo comparisons of servo methods,
// spread over the cores, resumable and shardable (study_runner.hpp).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/atomic_file.hpp"
#include "histvs_sim/compare_study.hpp"

namespace histvs::cli {

namespace {

struct CompareArgs {
  sim::CompareOptions study;
  std::string methods;
  std::string out = "out/compare";
  std::string shard = "1/1";
  int threads = 2;
  bool quiet = false;
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(',', start);
    const std::string item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

nlohmann::json optionsJson(const sim::CompareOptions& o) {
  return {{"study", "compare"},
          {"scenario", o.scenario},
          {"draws", o.draws},
          {"seed", o.seed},
          {"max_translation_m", o.max_translation_m},
          {"max_rotation_deg", o.max_rotation_deg},
          {"max_iterations", o.max_iterations},
          {"methods", o.methods}};
}

sim::CompareOptions optionsFromJson(const nlohmann::json& j) {
  sim::CompareOptions o;
  o.scenario = j.at("scenario");
  o.draws = j.at("draws");
  o.seed = j.at("seed");
  o.max_translation_m = j.at("max_translation_m");
  o.max_rotation_deg = j.at("max_rotation_deg");
  o.max_iterations = j.at("max_iterations");
  o.methods = j.at("methods").get<std::vector<std::string>>();
  return o;
}

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) detail::fail("Cannot read '", p.string(), "'.");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    detail::fail("'", p.string(), "' is not valid JSON: ", e.what());
  }
}

void writeSummary(const std::filesystem::path& dir, const std::vector<sim::StudyRow>& rows,
                  const sim::CompareOptions& o) {
  sim::writeFileAtomic((dir / "summary.json").string(), sim::compareSummary(rows, o).dump(2) + "\n");
}

void printTable(const nlohmann::json& summary) {
  std::printf("%-20s %6s %8s %8s %10s\n", "method", "draws", "success", "precise", "median it");
  for (const auto& [name, m] : summary["methods"].items()) {
    const auto& med = m["median_iterations_of_successes"];
    std::printf("%-20s %6d %8d %8d %10s\n", name.c_str(), m["draws"].get<int>(), m["success"].get<int>(),
                m["precise"].get<int>(), med.is_null() ? "-" : std::to_string(med.get<int>()).c_str());
  }
}

int runCompare(CompareArgs a) {
  a.study.methods = a.methods.empty() ? sim::compareMethods() : splitList(a.methods);
  a.study.validate();
  const sim::Shard shard = sim::parseShard(a.shard);
  const std::filesystem::path dir(a.out);
  std::filesystem::create_directories(dir);
  // A rerun into the same folder resumes the same study, never a different one.
  const nlohmann::json opts = optionsJson(a.study);
  if (std::filesystem::exists(dir / "study.json")) {
    if (readJson(dir / "study.json") != opts)
      detail::fail("'", (dir / "study.json").string(),
                   "' describes a different study; use another --out or remove that folder.");
  } else {
    sim::writeFileAtomic((dir / "study.json").string(), opts.dump(2) + "\n");
  }
  sim::StudyOptions so;
  so.out_dir = a.out;
  so.threads = a.threads;
  so.shard = shard;
  so.quiet = a.quiet;
  so.label = "study compare";
  const sim::StudyOutcome out = sim::runStudy(sim::compareJobs(a.study), so);
  writeSummary(dir, out.rows, a.study);
  if (out.interrupted) {
    std::fprintf(stderr, "histvs study: interrupted after %d runs; rerun the same command to resume.\n", out.ran);
    return 130;
  }
  printTable(sim::compareSummary(out.rows, a.study));
  std::printf("results in %s (results.csv, summary.json)\n", a.out.c_str());
  return 0;
}

int runMerge(const std::string& out, const std::vector<std::string>& inputs) {
  if (inputs.empty()) detail::fail("study merge needs at least one shard folder.");
  nlohmann::json opts;
  std::map<int, sim::StudyRow> rows;
  for (const std::string& in : inputs) {
    const nlohmann::json o = readJson(std::filesystem::path(in) / "study.json");
    if (opts.is_null())
      opts = o;
    else if (o != opts)
      detail::fail("Shard '", in, "' belongs to a different study than '", inputs.front(), "'.");
    for (sim::StudyRow& r : sim::readRows((std::filesystem::path(in) / "results.csv").string()))
      rows[std::stoi(sim::field(r, "run"))] = std::move(r);
  }
  std::vector<sim::StudyRow> all;
  for (auto& [id, r] : rows) all.push_back(std::move(r));
  const sim::CompareOptions o = optionsFromJson(opts);
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  sim::writeFileAtomic((dir / "study.json").string(), opts.dump(2) + "\n");
  sim::writeFileAtomic((dir / "results.csv").string(), sim::rowsToCsv(all));
  writeSummary(dir, all, o);
  const std::size_t expected = static_cast<std::size_t>(o.draws) * o.methods.size();
  if (all.size() != expected)
    std::fprintf(stderr, "histvs study merge: %zu of %zu runs present (missing shards or unfinished runs).\n",
                 all.size(), expected);
  printTable(sim::compareSummary(all, o));
  return all.size() == expected ? 0 : 1;
}

}  // namespace

void addStudyCommand(CLI::App& root, Run& run) {
  CLI::App* study = root.add_subcommand("study", "Monte-Carlo studies over many closed-loop runs");
  study->require_subcommand(1);

  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = study->add_subcommand("compare", "Servo methods side by side from the same random offsets");
  c->footer("Methods:\n" + sim::describeMethods());
  c->add_option("--scenario", a->study.scenario, "Scene, camera and desired pose from this preset")->capture_default_str();
  c->add_option("--draws", a->study.draws, "Random initial offsets")->capture_default_str();
  c->add_option("--seed", a->study.seed, "Seed of the draws")->capture_default_str();
  c->add_option("--max-translation", a->study.max_translation_m, "Translation uniform in a ball of this radius (m)")
      ->capture_default_str();
  c->add_option("--max-rotation", a->study.max_rotation_deg, "Rotation angle uniform up to this (deg)")
      ->capture_default_str();
  c->add_option("--methods", a->methods, "Comma-separated methods (default: all)");
  c->add_option("--max-iterations", a->study.max_iterations, "Iteration limit per run")->capture_default_str();
  c->add_option("--threads", a->threads, "Runs in parallel")->capture_default_str();
  c->add_option("--shard", a->shard, "Run only shard k of N (k/N, 1-based)")->capture_default_str();
  c->add_option("--out", a->out, "Output folder")->capture_default_str();
  c->add_flag("--quiet", a->quiet, "No progress line");
  c->callback([&run, a] { run = [a] { return runCompare(*a); }; });

  auto out = std::make_shared<std::string>("out/merged");
  auto inputs = std::make_shared<std::vector<std::string>>();
  CLI::App* m = study->add_subcommand("merge", "Combine shard folders into what an unsplit run writes");
  m->add_option("--out", *out, "Output folder")->capture_default_str();
  m->add_option("shards", *inputs, "Shard output folders")->required();
  m->callback([&run, out, inputs] { run = [out, inputs] { return runMerge(*out, *inputs); }; });
}

}  // namespace histvs::cli
