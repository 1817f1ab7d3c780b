#include "gauntlet/harness/dataset.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "gauntlet/harness/scenario_loader.h"
#include "parallel.h"

namespace gauntlet::harness {

namespace fs = std::filesystem;
namespace li = estimator::learned_imu;
using json = nlohmann::json;

namespace {

constexpr const char* kManifestSchema = "gauntlet.dataset/1";

SourceLocation Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

std::uint64_t Fnv1a(std::uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string Hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// A scenario's folder name in a dataset: its name.
std::string SequenceFile(const Scenario& scenario, std::uint64_t seed) {
  return scenario.name + "/" + std::to_string(seed) + ".csv";
}

// The probe's bytes: the platform's truth and its IMU's samples at 7
// significant digits. The estimator's attitude and biases stay out: their
// last bits follow the CPU (Embree picks its SIMD kernels, SSE to AVX-512,
// at run time), and a hash must name the same data on every machine; the
// estimator's configuration is in the resolved scenario. Seven digits are
// far below any change of the physics or the IMU model (its noise alone
// moves the fourth) and far above a last-bit difference of libm.
std::string ProbeText(const li::ImuSequence& probe) {
  std::string text;
  char buf[32];
  const auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.7g,", v == 0.0 ? 0.0 : v);  // -0 and 0 alike
    text += buf;
  };
  const auto put3 = [&](const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) put(v(i));
  };
  put3(probe.X_BI.translation());
  for (const li::SequenceSample& x : probe.samples) {
    text += std::to_string(x.t) + ",";
    put3(x.w_I);
    put3(x.a_I);
    put3(x.p_WB);
    put(x.q_WB.w());
    put(x.q_WB.x());
    put(x.q_WB.y());
    put(x.q_WB.z());
    text += "\n";
  }
  return text;
}

}  // namespace

DatasetSpec LoadDatasetSpec(const fs::path& path, const Catalog& catalog) {
  const std::string file = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw InputError(file + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError(FormatLocation({file, e.mark.line + 1, e.mark.column + 1}) + "invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(Where(file, root), "dataset", "", "must be a map of dataset fields");
  DatasetSpec spec;
  spec.file = file;
  // A field that must be a single value (not a list or a map).
  const auto scalar = [&](const YAML::Node& node, const std::string& field) {
    if (!node.IsScalar()) throw InputError(Where(file, node), field, "", "must be a single value, not a list or a map");
    return node.as<std::string>();
  };
  static const std::set<std::string> kKeys = {"gauntlet_dataset", "name", "description", "sequences"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (kKeys.count(key) == 0) {
      throw InputError(Where(file, kv.first), key, "",
                       "unknown key (valid: gauntlet_dataset, name, description, sequences)");
    }
  }
  if (!root["gauntlet_dataset"] || scalar(root["gauntlet_dataset"], "gauntlet_dataset") != "1") {
    throw InputError(Where(file, root["gauntlet_dataset"] ? root["gauntlet_dataset"] : root), "gauntlet_dataset",
                     root["gauntlet_dataset"] ? scalar(root["gauntlet_dataset"], "gauntlet_dataset") : "",
                     "must be 1 (the dataset schema)");
  }
  if (!root["name"] || !root["name"].IsScalar() || root["name"].as<std::string>().empty()) {
    throw InputError(Where(file, root), "name", "", "a dataset needs a name");
  }
  spec.name = root["name"].as<std::string>();
  if (root["description"]) spec.description = scalar(root["description"], "description");
  const YAML::Node seqs = root["sequences"];
  if (!seqs || !seqs.IsSequence() || seqs.size() == 0) {
    throw InputError(Where(file, seqs ? seqs : root), "sequences", "", "must list at least one {scenario, split}");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    const YAML::Node e = seqs[i];
    const std::string at = "sequences[" + std::to_string(i) + "]";
    if (!e.IsMap()) throw InputError(Where(file, e), at, "", "must be a map {scenario, split}");
    for (const auto& kv : e) {
      const std::string key = kv.first.as<std::string>();
      if (key != "scenario" && key != "split") {
        throw InputError(Where(file, kv.first), at + "." + key, "", "unknown key (valid: scenario, split)");
      }
    }
    DatasetEntry entry;
    entry.where = Where(file, e);
    if (!e["scenario"]) throw InputError(entry.where, at + ".scenario", "", "missing");
    if (!e["split"]) throw InputError(entry.where, at + ".split", "", "missing");
    entry.split = scalar(e["split"], at + ".split");
    if (entry.split != "train" && entry.split != "validation" && entry.split != "test") {
      throw InputError(Where(file, e["split"]), at + ".split", entry.split, "must be train, validation or test");
    }
    entry.scenario_file = (path.parent_path() / scalar(e["scenario"], at + ".scenario")).lexically_normal().string();
    const Scenario scenario = LoadScenario(entry.scenario_file, catalog);
    if (std::abs(scenario.sensors.imu.rate_hz - li::kSampleRateHz) > 1e-9) {
      throw InputError(Where(file, e["scenario"]), at + ".scenario", entry.scenario_file,
                       "its IMU runs at " + FormatNumber(scenario.sensors.imu.rate_hz) +
                           " Hz; the learned inertial odometry's data must be sampled at 200 Hz");
    }
    if (!names.insert(scenario.name).second) {
      throw InputError(Where(file, e["scenario"]), at + ".scenario", entry.scenario_file,
                       "scenario name '" + scenario.name + "' is listed twice (sequences are stored by name)");
    }
    spec.entries.push_back(entry);
  }
  return spec;
}

std::string DatasetGeneratorHash(const DatasetSpec& spec, const Catalog& catalog) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = Fnv1a(h, kManifestSchema);
  for (const DatasetEntry& entry : spec.entries) {
    Scenario scenario = LoadScenario(entry.scenario_file, catalog);
    h = Fnv1a(h, entry.split);
    h = Fnv1a(h, ScenarioToJson(scenario).dump());
    scenario.seeds = 1;
    scenario.duration_s = std::min(scenario.duration_s, kProbeSeconds);
    h = Fnv1a(h, ProbeText(RunImuSequences(scenario, RunOptions{}).front()));
  }
  return Hex(h);
}

namespace {

// Whether `inner` is `outer` or lies inside it (both absolute and normal).
bool Within(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end();
}

// The folder a dataset is generated into, absolute and normal, after the
// checks that keep a generation from deleting what is not a dataset: `out`
// is replaced whole, so it must be new, empty, or an earlier dataset, and
// it must not hold the working folder or the dataset's own files.
fs::path DatasetTarget(const fs::path& out, const DatasetSpec& spec) {
  const std::string flag = "dataset --out " + out.string();
  if (out.empty()) throw InputError("dataset --out: must name a folder");
  fs::path target = fs::weakly_canonical(fs::absolute(out));
  if (target.filename().empty()) target = target.parent_path();  // a trailing '/'
  if (target == target.root_path()) throw InputError(flag + ": must not be a file system's root");
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw InputError(flag + ": exists and is not a folder");
    const bool empty = fs::directory_iterator(target) == fs::directory_iterator();
    if (!empty && !fs::exists(target / "dataset.json")) {
      throw InputError(flag + ": holds files and no dataset.json; a generation replaces the whole folder, so it "
                       "must be new, empty or an earlier dataset");
    }
  }
  if (Within(fs::weakly_canonical(fs::current_path()), target)) {
    throw InputError(flag + ": holds the working folder; a generation replaces the whole folder");
  }
  std::vector<std::string> inputs = {spec.file};
  for (const DatasetEntry& entry : spec.entries) inputs.push_back(entry.scenario_file);
  for (const std::string& input : inputs) {
    if (!input.empty() && Within(fs::weakly_canonical(fs::absolute(input)), target)) {
      throw InputError(flag + ": holds " + input + ", an input of the dataset; a generation replaces the whole folder");
    }
  }
  return target;
}

}  // namespace

json GenerateDataset(const DatasetSpec& spec, const Catalog& catalog, const fs::path& out_arg, const RunOptions& options) {
  const fs::path out = DatasetTarget(out_arg, spec);
  const fs::path partial = out.parent_path() / (out.filename().string() + ".partial");
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::create_directories(partial);
  json manifest;
  manifest["schema"] = kManifestSchema;
  manifest["name"] = spec.name;
  manifest["description"] = spec.description;
  manifest["dataset_file"] = spec.file;
  manifest["generator_hash"] = DatasetGeneratorHash(spec, catalog);
  manifest["sequences"] = json::array();
  // The scenarios are independent, so they run options.threads at a time,
  // each on one thread; the files and the manifest's order do not depend on
  // the thread count.
  const std::size_t n = spec.entries.size();
  std::vector<Scenario> scenarios;
  scenarios.reserve(n);
  for (const DatasetEntry& entry : spec.entries) scenarios.push_back(LoadScenario(entry.scenario_file, catalog));
  std::vector<std::vector<li::ImuSequence>> sequences(n);
  const int count = static_cast<int>(n);
  const bool several = std::min(options.threads, count) > 1;
  RunOptions per_entry = options;
  if (several) {
    per_entry.threads = 1;
    per_entry.progress = false;  // one line per finished scenario instead
  }
  std::mutex print_mutex;
  int finished = 0;
  ParallelFor(count, options.threads, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    sequences[k] = RunImuSequences(scenarios[k], per_entry);
    if (several && options.progress) {
      std::lock_guard<std::mutex> lock(print_mutex);
      std::fprintf(stderr, "dataset: %d/%d %s\n", ++finished, count, scenarios[k].name.c_str());
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const DatasetEntry& entry = spec.entries[i];
    const Scenario& scenario = scenarios[i];
    for (std::size_t s = 0; s < sequences[i].size(); ++s) {
      const std::uint64_t seed = scenario.seed + s;
      const std::string rel = SequenceFile(scenario, seed);
      fs::create_directories((partial / rel).parent_path());
      li::WriteSequenceCsv(partial / rel, sequences[i][s]);
      manifest["sequences"].push_back({{"file", rel},
                                       {"scenario", entry.scenario_file},
                                       {"platform", scenario.platform},
                                       {"world", scenario.world.name},
                                       {"split", entry.split},
                                       {"seed", seed},
                                       {"samples", sequences[i][s].samples.size()},
                                       {"duration_s", scenario.duration_s}});
    }
    sequences[i].clear();
  }
  {
    std::ofstream m(partial / "dataset.json");
    m << manifest.dump(2) << "\n";
    if (!m) throw RunError((partial / "dataset.json").string() + ": write failed");
  }
  fs::remove_all(out, ec);
  fs::rename(partial, out);
  return manifest;
}

LoadedDataset ReadDataset(const fs::path& dir) {
  const fs::path manifest_path = dir / "dataset.json";
  std::ifstream in(manifest_path);
  if (!in) throw InputError(manifest_path.string() + ": cannot be read (not a generated dataset?)");
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(manifest_path.string() + ": " + e.what());
  }
  if (manifest.value("schema", "") != kManifestSchema) {
    throw InputError(manifest_path.string() + ": schema must be " + std::string(kManifestSchema));
  }
  LoadedDataset data;
  data.name = manifest.value("name", "");
  data.generator_hash = manifest.value("generator_hash", "");
  for (const auto& s : manifest.at("sequences")) {
    li::ImuSequence seq = li::ReadSequenceCsv(dir / s.at("file").get<std::string>());
    const std::string split = s.at("split").get<std::string>();
    if (split == "train") {
      data.train.push_back(std::move(seq));
    } else if (split == "validation") {
      data.validation.push_back(std::move(seq));
    } else {
      data.test.push_back(std::move(seq));
    }
  }
  return data;
}

}  // namespace gauntlet::harness
