// SPDX-License-Identifier: MPL-2.0
// `descry synth ...`: the synthetic data of descry (include/descry/synth/).
//
//   descry synth people [--json]
//   descry synth sequence --person P --motion M [--frames N] [--vertices K] [--unstructured]
//                         [--noise S] [--seed S] [--format off|obj] -o DIR [--json]
//   descry synth database [--people N] [--motions a,b,...] [--frames N] [--vertices K]
//                         [--unstructured] [--threads T] -o DIR [--json]
//   descry synth shapes [--per-class N] [--classes a,b] [--vertices K] [--seed S] -o DIR [--json]
//
// Database layout (read by `descry roc`, documented in docs/synth.md):
//   DIR/database.json, DIR/person_XX/<motion>/frame_NNNN.off + sequence.json
// (sequence.json holds the person, the skeleton joints per frame and the ground-truth matrix
// under ground_truth.distance). Shapes layout: DIR/<class>/<class>_NN.off + DIR/classes.csv
// ("file,class" lines) + DIR/classes.json.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <descry/synth/export.hpp>
#include <descry/synth/sequence.hpp>
#include <descry/synth/shapes.hpp>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common.hpp"

namespace descry::cli {

namespace synth_cli {

inline json person_json(int i, const synth::Person& p) {
  json j;
  j["index"] = i;
  j["folder"] = "person_" + std::string(i < 10 ? "0" : "") + std::to_string(i);
  j["name"] = p.name;
  j["gender"] = synth::to_string(p.gender);
  j["height"] = p.height;
  j["build"] = p.build;
  j["lower"] = synth::to_string(p.lower);
  j["long_hair"] = p.long_hair;
  j["leg_scale"] = p.leg_scale;
  j["arm_scale"] = p.arm_scale;
  return j;
}

/// Person by index ("3") or name ("p03-f-long-dress-longhair").
inline int parse_person(const std::string& s) {
  for (int i = 0; i < synth::person_count; ++i)
    if (synth::person(i).name == s) return i;
  try {
    std::size_t pos = 0;
    const int i = std::stoi(s, &pos);
    if (pos == s.size() && i >= 0 && i < synth::person_count) return i;
  } catch (const std::exception&) {
  }
  throw InvalidArgument("--person: '" + s + "' is neither an index in [0, " +
                        std::to_string(synth::person_count) +
                        ") nor a person name (see `descry synth people`)");
}

/// --motions as given (`given`: the flag was used, so an empty value is refused, never "all").
inline std::vector<std::string> parse_motions(const std::string& s, bool given) {
  if (!given) return synth::database_motions();
  std::vector<std::string> out;
  for (const std::string& tok : parse_names(s, "--motions")) {
    if (tok == "all") {
      for (auto n : synth::motion_names) out.emplace_back(n);
      continue;
    }
    if (!synth::is_motion(tok)) throw InvalidArgument("--motions: unknown motion '" + tok + "'");
    out.push_back(tok);
  }
  if (out.empty()) throw InvalidArgument("--motions: empty list");
  return out;
}

inline std::string folder_of(int i) { return "person_" + std::string(i < 10 ? "0" : "") + std::to_string(i); }

inline unsigned thread_count(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned h = std::thread::hardware_concurrency();
  return h == 0 ? 1u : h;
}

/// Runs job(k) for k in [0, n) on `threads` threads; the first exception is rethrown.
template <class Job>
void parallel_for(std::size_t n, unsigned threads, Job job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr err;
  std::mutex m;
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next++;
      if (k >= n) return;
      try {
        job(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!err) err = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (err) std::rethrow_exception(err);
}

struct GenArgs {
  std::string person, motion, motions, out, format = "off";
  int frames = 100, people = synth::person_count;
  Index vertices = 1000;
  bool unstructured = false, json = false, dry_run = false, quiet = false, motions_given = false;
  double noise = 0.0;
  std::uint64_t seed = 1;
  unsigned threads = 0;
};

inline synth::SequenceOptions sequence_options(const GenArgs& a) {
  synth::SequenceOptions o;
  o.frames = a.frames;
  o.unstructured = a.unstructured;
  o.noise = a.noise;
  o.seed = a.seed;
  // Unstructured frames: a 2 cm grid keeps the limbs and is ~10x cheaper than the rest mesh's.
  o.mesh.max_cell = 0.02;
  o.mesh.oversampling = 1.0;
  o.mesh.relax_iterations = 2;
  return o;
}

inline void check_common(const GenArgs& a) {
  if (a.format != "off" && a.format != "obj")
    throw InvalidArgument("--format: '" + a.format + "' (choose off or obj)");
  if (a.out.empty()) throw InvalidArgument("-o DIR is required");
  std::error_code ec;
  if (std::filesystem::exists(a.out, ec) && !std::filesystem::is_directory(a.out, ec))
    throw IoError(a.out, "", "-o: exists and is not a folder");
}

/// Bytes one sequence takes while it is made and written: its frames (positions and faces, about
/// 2 faces per vertex; unstructured frames vary by 10%), the ground-truth matrix and its
/// computation (two frames x frames matrices) and the skeleton of every frame.
inline std::uint64_t sequence_bytes(const GenArgs& a) {
  const auto f = static_cast<std::uint64_t>(a.frames), v = static_cast<std::uint64_t>(a.vertices);
  const std::uint64_t frames =
      ResourceBudget::product({f, v + v / 10, 3 * sizeof(double) + 2 * 3 * sizeof(Index)});
  return add_bytes(add_bytes(frames, ResourceBudget::product({2, f, f, sizeof(double)})),
                   ResourceBudget::product({f, 64 * 3 * sizeof(double)}));
}

/// "--frames 100 --vertices 1000" as the user typed them, for messages.
inline std::string size_flags(const GenArgs& a) {
  return "--frames " + std::to_string(a.frames) + " --vertices " + std::to_string(a.vertices);
}

/// The numeric options of sequence and database, validated by add_number.
inline void add_gen_numbers(CLI::App* sub, GenArgs& a, bool database) {
  add_number(sub, "--frames", a.frames, at_least(1),
             database ? "frames per sequence" : "number of frames (25 per second)");
  add_number(
      sub, "--vertices", a.vertices, at_least(100),
      database ? "vertices per mesh" : "vertices of the mesh (rest mesh; unstructured frames vary by 10%)");
  auto* unstructured = sub->add_flag("--unstructured", a.unstructured,
                                     database ? "re-polygonise every frame (slow: ~0.3 s per frame)"
                                              : "re-polygonise every frame (no correspondence, parts merge)");
  add_number(sub, "--noise", a.noise, between(0, 1),
             database ? "unstructured: surface noise, metres"
                      : "unstructured: normal surface noise, metres (standard deviation)")
      ->needs(unstructured);
  add_number(sub, "--seed", a.seed, any_number(), "seed of the unstructured frames");
}

inline double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace synth_cli

}  // namespace descry::cli

void register_cmd_synth(CLI::App& app) {
  using namespace descry;
  using namespace descry::cli;
  using namespace descry::cli::synth_cli;
  auto* synth_cmd =
      app.add_subcommand("synth", "synthetic 3D video of people and an articulated-shape benchmark");
  synth_cmd->require_subcommand(1);

  // --- people ---
  auto people_json = std::make_shared<bool>(false);
  auto* people = synth_cmd->add_subcommand("people", "list the synthetic people and their parameters");
  people->add_flag("--json", *people_json, "machine-readable output");
  people->callback([people_json] {
    json list = json::array();
    for (int i = 0; i < synth::person_count; ++i) list.push_back(person_json(i, synth::person(i)));
    if (*people_json) {
      print_json(json{{"people", list}, {"motions", synth::database_motions()}});
      return;
    }
    std::printf("%-3s %-11s %-30s %-6s %6s %5s %-15s %s\n", "#", "folder", "name", "gender", "height",
                "build", "lower", "hair");
    for (const auto& p : list)
      std::printf("%-3d %-11s %-30s %-6s %6.2f %5.2f %-15s %s\n", p["index"].get<int>(),
                  p["folder"].get<std::string>().c_str(), p["name"].get<std::string>().c_str(),
                  p["gender"].get<std::string>().c_str(), p["height"].get<double>(), p["build"].get<double>(),
                  p["lower"].get<std::string>().c_str(), p["long_hair"].get<bool>() ? "long" : "short");
    std::printf("motions:");
    for (auto n : synth::motion_names) std::printf(" %s", std::string(n).c_str());
    std::printf("\n");
  });

  // --- sequence ---
  auto sa = std::make_shared<GenArgs>();
  auto* seq =
      synth_cmd->add_subcommand("sequence", "one person performing one motion: frames + sequence.json");
  seq->add_option("--person", sa->person, "person index (0-13) or name")->required();
  seq->add_option("--motion", sa->motion, "motion name (see `descry synth people`)")->required();
  add_gen_numbers(seq, *sa, false);
  seq->add_option("--format", sa->format, "frame format: off or obj");
  seq->add_option("-o,--output", sa->out, "output folder")->required();
  seq->add_flag("--json", sa->json, "machine-readable summary");
  seq->callback([sa] {
    check_common(*sa);
    const int p = parse_person(sa->person);
    if (!synth::is_motion(sa->motion)) throw InvalidArgument("--motion: unknown motion '" + sa->motion + "'");
    budget().require(sequence_bytes(*sa), "a sequence of " + size_flags(*sa));
    const auto t0 = std::chrono::steady_clock::now();
    synth::PersonModelOptions po;
    po.vertices = sa->vertices;
    const synth::PersonModel model = synth::make_person_model(synth::person(p), po);
    const synth::Sequence s = synth::make_sequence(model, sa->motion, sequence_options(*sa));
    const Eigen::MatrixXd D =
        synth::write_sequence(s, {p, synth::person(p), sa->seed, "." + sa->format}, sa->out);
    json j;
    j["output"] = sa->out;
    j["person"] = person_json(p, synth::person(p));
    j["motion"] = sa->motion;
    j["frames"] = s.frames.size();
    j["vertices"] = num_vertices(model.rest_mesh);
    j["faces"] = num_faces(model.rest_mesh);
    j["unstructured"] = sa->unstructured;
    j["max_ground_truth"] = D.maxCoeff();
    j["seconds"] = seconds(t0);
    check_finite(j);
    if (sa->json)
      print_json(j);
    else
      std::printf("wrote %zu frames of %s / %s (%d vertices) to %s; max ground-truth distance %.3f m\n",
                  s.frames.size(), synth::person(p).name.c_str(), sa->motion.c_str(),
                  static_cast<int>(num_vertices(model.rest_mesh)), sa->out.c_str(), D.maxCoeff());
  });

  // --- database ---
  auto da = std::make_shared<GenArgs>();
  auto* db =
      synth_cmd->add_subcommand("database", "people x motions sequences (default 14 x 28 x 100 frames)");
  add_number(db, "--people", da->people, between(1, synth::person_count), "first N people (1-14)");
  db->add_option("--motions", da->motions,
                 "comma-separated motions (default: the 28 of the paper; 'all' adds run)")
      ->each([da](const std::string&) { da->motions_given = true; });
  add_gen_numbers(db, *da, true);
  db->add_option("--format", da->format, "frame format: off or obj");
  add_number(db, "--threads", da->threads, between(0, 1024), "worker threads (default: all cores)");
  db->add_option("-o,--output", da->out, "output folder")->required();
  db->add_flag("--json", da->json, "machine-readable summary");
  db->add_flag("--dry-run", da->dry_run,
               "print the predicted work (sequences, frames, memory) without computing");
  db->add_flag("--quiet", da->quiet, "no progress bar on stderr");
  db->callback([da] {
    check_common(*da);
    const std::vector<std::string> motions = parse_motions(da->motions, da->motions_given);
    const unsigned threads = thread_count(da->threads);
    {
      // Sequences are made `threads` at a time; the person models (one per person) stay.
      const std::uint64_t n = static_cast<std::uint64_t>(da->people) * motions.size();
      const std::uint64_t in_flight = std::min<std::uint64_t>(threads, n);
      const std::uint64_t models = ResourceBudget::product({static_cast<std::uint64_t>(da->people),
                                                            static_cast<std::uint64_t>(da->vertices),
                                                            3 * sizeof(double) + 2 * 3 * sizeof(Index) + 64});
      const std::uint64_t bytes =
          add_bytes(models, ResourceBudget::product({in_flight, sequence_bytes(*da)}));
      if (da->dry_run) {
        json j;
        j["dry_run"] = true;
        j["output"] = da->out;
        j["people"] = da->people;
        j["motions"] = motions;
        j["sequences"] = n;
        j["frames"] = ResourceBudget::product({n, static_cast<std::uint64_t>(da->frames)});
        j["vertices"] = da->vertices;
        j["unstructured"] = da->unstructured;
        j["threads"] = threads;
        j["predicted_bytes"] = bytes;
        j["predicted_memory"] = ResourceBudget::human(bytes);
        j["memory_budget"] = ResourceBudget::human(budget().bytes);
        j["within_budget"] = bytes <= budget().bytes;
        if (da->json) {
          print_json(j);
        } else {
          std::printf(
              "dry run: %llu sequences (%d people x %zu motions) of %d frames, %llu frames of %lld vertices; "
              "about %s (budget %s)\n",
              static_cast<unsigned long long>(n), da->people, motions.size(), da->frames,
              static_cast<unsigned long long>(j["frames"].get<std::uint64_t>()),
              static_cast<long long>(da->vertices), ResourceBudget::human(bytes).c_str(),
              ResourceBudget::human(budget().bytes).c_str());
        }
        return;
      }
      budget().require(bytes, "a database of " + std::to_string(n) + " sequences of " + size_flags(*da) +
                                  " (" + std::to_string(in_flight) + " made at a time)");
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<synth::PersonModel>> models(static_cast<std::size_t>(da->people));
    parallel_for(models.size(), threads, [&](std::size_t i) {
      synth::PersonModelOptions po;
      po.vertices = da->vertices;
      models[i] = std::make_unique<synth::PersonModel>(
          synth::make_person_model(synth::person(static_cast<int>(i)), po));
    });
    const double t_models = seconds(t0);
    const std::size_t n = models.size() * motions.size();
    std::vector<double> dmax(n, 0.0);
    const std::filesystem::path root = da->out;
    ProgressBar bar("synth database", !da->quiet);
    std::atomic<std::size_t> done{0};
    parallel_for(n, threads, [&](std::size_t k) {
      const std::size_t p = k / motions.size(), m = k % motions.size();
      synth::SequenceOptions o = sequence_options(*da);
      o.seed = synth::derive_seed(da->seed, k);
      const synth::Sequence s = synth::make_sequence(*models[p], motions[m], o);
      const Eigen::MatrixXd D = synth::write_sequence(
          s, {static_cast<int>(p), synth::person(static_cast<int>(p)), o.seed, "." + da->format},
          root / folder_of(static_cast<int>(p)) / motions[m]);
      dmax[k] = D.maxCoeff();
      bar.update(++done, n);
    });
    bar.finish();
    // database.json, deterministic (fixed formats, fixed order).
    std::string j =
        "{\n  \"format\": \"descry-synth-database/1\",\n  \"frames\": " + std::to_string(da->frames) +
        ",\n  \"vertices\": " + std::to_string(da->vertices) +
        ",\n  \"unstructured\": " + (da->unstructured ? "true" : "false") +
        ",\n  \"seed\": " + std::to_string(da->seed) +
        ",\n  \"up\": [0, 0, 1],\n  \"units\": \"m\",\n  \"people\": [\n";
    for (std::size_t p = 0; p < models.size(); ++p) {
      const synth::Person P = synth::person(static_cast<int>(p));
      char buf[256];
      std::snprintf(
          buf, sizeof buf,
          "    {\"index\": %zu, \"folder\": \"%s\", \"name\": \"%s\", \"gender\": \"%s\", \"height\": %.4f, "
          "\"build\": %.4f, \"lower\": \"%s\", \"long_hair\": %s}%s\n",
          p, folder_of(static_cast<int>(p)).c_str(), P.name.c_str(), synth::to_string(P.gender), P.height,
          P.build, synth::to_string(P.lower), P.long_hair ? "true" : "false",
          p + 1 < models.size() ? "," : "");
      j += buf;
    }
    j += "  ],\n  \"motions\": [";
    for (std::size_t m = 0; m < motions.size(); ++m) j += (m ? ", \"" : "\"") + motions[m] + "\"";
    j += "],\n  \"sequences\": [\n";
    double all_max = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t p = k / motions.size(), m = k % motions.size();
      all_max = std::max(all_max, dmax[k]);
      char buf[256];
      std::snprintf(
          buf, sizeof buf,
          "    {\"person\": \"%s\", \"motion\": \"%s\", \"path\": \"%s/%s\", \"max_ground_truth\": %.6f}%s\n",
          folder_of(static_cast<int>(p)).c_str(), motions[m].c_str(), folder_of(static_cast<int>(p)).c_str(),
          motions[m].c_str(), dmax[k], k + 1 < n ? "," : "");
      j += buf;
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", all_max);
    j += "  ],\n  \"max_ground_truth\": " + std::string(buf) + "\n}\n";
    synth::write_text(root / "database.json", j);
    json out;
    out["output"] = da->out;
    out["people"] = da->people;
    out["motions"] = motions;
    out["sequences"] = n;
    out["frames"] = n * static_cast<std::size_t>(da->frames);
    out["vertices"] = da->vertices;
    out["unstructured"] = da->unstructured;
    out["threads"] = threads;
    out["max_ground_truth"] = all_max;
    out["seconds_models"] = t_models;
    out["seconds"] = seconds(t0);
    check_finite(out);
    if (da->json)
      print_json(out);
    else
      std::printf("wrote %zu sequences (%d people x %zu motions x %d frames) to %s in %.1f s\n", n,
                  da->people, motions.size(), da->frames, da->out.c_str(), seconds(t0));
  });

  // --- shapes ---
  struct ShapeArgs {
    std::string out, classes;
    int per_class = 20;
    Index vertices = 1500;
    std::uint64_t seed = 2024;
    unsigned threads = 0;
    bool json = false, classes_given = false;
  };
  auto ha = std::make_shared<ShapeArgs>();
  auto* sh = synth_cmd->add_subcommand("shapes",
                                       "McGill-like articulated-shape benchmark (10 classes) + classes.csv");
  add_number(sh, "--per-class", ha->per_class, at_least(1),
             "instances per class (>= 1; the benchmark uses 20)");
  sh->add_option(
        "--classes", ha->classes,
        "comma-separated subset of: human,hand,octopus,spider,ant,crab,pliers,spectacles,snake,teddy")
      ->each([ha](const std::string&) { ha->classes_given = true; });
  add_number(sh, "--vertices", ha->vertices, at_least(100), "vertices per shape");
  add_number(sh, "--seed", ha->seed, any_number(), "benchmark seed");
  add_number(sh, "--threads", ha->threads, between(0, 1024), "worker threads (default: all cores)");
  sh->add_option("-o,--output", ha->out, "output folder")->required();
  sh->add_flag("--json", ha->json, "machine-readable summary");
  sh->callback([ha] {
    std::vector<synth::ShapeClass> cls;
    if (!ha->classes_given) {
      for (int c = 0; c < synth::shape_class_count; ++c) cls.push_back(static_cast<synth::ShapeClass>(c));
    } else {
      for (const std::string& tok : parse_names(ha->classes, "--classes")) {
        int found = -1;
        for (int c = 0; c < synth::shape_class_count; ++c)
          if (tok == synth::to_string(static_cast<synth::ShapeClass>(c))) found = c;
        if (found < 0) throw InvalidArgument("--classes: unknown class '" + tok + "'");
        cls.push_back(static_cast<synth::ShapeClass>(found));
      }
    }
    {
      std::error_code ec;
      if (std::filesystem::exists(ha->out, ec) && !std::filesystem::is_directory(ha->out, ec))
        throw IoError(ha->out, "", "-o: exists and is not a folder");
      // The file list and manifests (about 150 bytes per shape), and the shapes made at a time.
      const std::uint64_t n =
          ResourceBudget::product({cls.size(), static_cast<std::uint64_t>(ha->per_class)});
      const std::uint64_t at_once = std::min<std::uint64_t>(thread_count(ha->threads), n);
      const std::uint64_t bytes =
          add_bytes(ResourceBudget::product({n, 150}),
                    ResourceBudget::product(
                        {at_once, static_cast<std::uint64_t>(ha->vertices), 8 * 3 * sizeof(double)}));
      budget().require(bytes,
                       std::to_string(n) + " shapes (--per-class " + std::to_string(ha->per_class) + ")");
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::filesystem::path root = ha->out;
    const std::size_t n = cls.size() * static_cast<std::size_t>(ha->per_class);
    std::vector<std::string> files(n);
    std::vector<int> attempts(n);
    parallel_for(n, thread_count(ha->threads), [&](std::size_t k) {
      const synth::ShapeClass c = cls[k / static_cast<std::size_t>(ha->per_class)];
      const int i = static_cast<int>(k % static_cast<std::size_t>(ha->per_class));
      const synth::ShapeInstance s = synth::make_shape(c, i, {.vertices = ha->vertices, .seed = ha->seed});
      std::filesystem::create_directories(root / synth::to_string(c));
      files[k] = std::string(synth::to_string(c)) + "/" + s.name + ".off";
      write_mesh(root / files[k], synth::rounded(s.mesh));
      attempts[k] = s.attempts;
    });
    std::string csv = "file,class\n", js = "{\n  \"format\": \"descry-synth-shapes/1\",\n  \"shapes\": [\n";
    for (std::size_t k = 0; k < n; ++k) {
      const std::string c = synth::to_string(cls[k / static_cast<std::size_t>(ha->per_class)]);
      csv += files[k] + "," + c + "\n";
      js += "    {\"file\": \"" + files[k] + "\", \"class\": \"" + c + "\"}" + (k + 1 < n ? ",\n" : "\n");
    }
    js += "  ]\n}\n";
    synth::write_text(root / "classes.csv", csv);
    synth::write_text(root / "classes.json", js);
    json out;
    out["output"] = ha->out;
    out["classes"] = cls.size();
    out["shapes"] = n;
    out["vertices"] = ha->vertices;
    int redraws = 0;
    for (int a : attempts) redraws += a - 1;
    out["redraws"] = redraws;
    out["seconds"] = seconds(t0);
    check_finite(out);
    if (ha->json)
      print_json(out);
    else
      std::printf("wrote %zu shapes (%zu classes) and classes.csv to %s in %.1f s\n", n, cls.size(),
                  ha->out.c_str(), seconds(t0));
  });
}
