// SPDX-License-Identifier: MPL-2.0
// The README's main job: a small 3D-video study on generated data, end to end.
//
// Two synthetic people each walk, run and sneak (corresponded meshes of ~1K vertices, so the
// ground truth is known). For every descriptor descry ships (SHvr, aMRG, MDS, SRG) it computes
// the frame-to-frame self-similarity matrices, filters them in time (eq. 11), and scores them
// by ROC against the temporal ground truth, pooled over all sequences as in Figure 6 of Huang,
// Tung et al. It then finds the best walk -> run transition. Everything it prints is also
// written to OUT (default out/demo): summary.json, one PNG and .npy per matrix, ROC CSVs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/sequence/matrix_image.hpp>
#include <descry/sequence/npy.hpp>
#include <descry/sequence/roc.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/sequence/transitions.hpp>
#include <descry/synth/ground_truth.hpp>
#include <descry/synth/sequence.hpp>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Clip {
  std::string person, motion;
  std::vector<descry::EigenMesh> frames;
  Eigen::MatrixXd gt;  // metres, mean corresponded-vertex distance after vertical alignment
};

}  // namespace

int main(int argc, char** argv) try {
  const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path("out/demo");
  fs::create_directories(out);
  const int frames = 40, people = 2;
  const std::vector<std::string> motions = {"walk", "run", "sneak"};
  const std::vector<int> windows = {0, 3};
  const double gt_nu = 0.2;  // similar when the GT distance is below 20% of the database maximum

  // 1. Synthetic 3D video with known correspondence.
  auto t0 = Clock::now();
  std::vector<Clip> clips;
  for (int p = 0; p < people; ++p) {
    const auto model = descry::synth::make_person_model(descry::synth::person(p));
    for (const auto& m : motions) {
      descry::synth::SequenceOptions so;
      so.frames = frames;
      auto seq = descry::synth::make_sequence(model, m, so);
      clips.push_back(
          {seq.person, m, std::move(seq.frames), descry::synth::ground_truth_matrix(seq.corresponded)});
    }
  }
  std::printf("generated %zu sequences x %d frames (%d vertices each) in %.1f s\n", clips.size(), frames,
              static_cast<int>(clips[0].frames[0].V.rows()), seconds_since(t0));

  double gt_max = 0;
  for (const auto& c : clips) gt_max = std::max(gt_max, c.gt.maxCoeff());

  // 2. Every built-in descriptor: self-similarity matrices, temporal filter, pooled ROC.
  const auto registry = descry::builtin_descriptors();
  std::ofstream summary(out / "summary.json");
  summary << "{\n  \"frames\": " << frames << ", \"sequences\": " << clips.size()
          << ",\n  \"descriptors\": {";
  std::map<std::string, std::vector<Eigen::MatrixXd>> matrices;
  bool first_desc = true;
  std::printf("\n%-8s %10s", "descr.", "extract/s");
  for (int w : windows) std::printf("   AUC N_t=%d", w);
  std::printf("\n");
  for (const std::string name : {"shvr", "amrg", "mds", "srg"}) {
    if (!registry.contains(name)) continue;
    // MDS on landmarks: a full 1000 x 1000 eigenproblem per frame would dominate the demo.
    const descry::DescriptorSettings settings =
        name == "mds"
            ? descry::DescriptorSettings{{"method", "landmark"}, {"landmarks", "100"}, {"points", "300"}}
            : descry::DescriptorSettings{};
    const auto d = registry.create(name, settings);
    t0 = Clock::now();
    std::size_t extracted = 0;
    for (const auto& c : clips) {
      // Frames are independent: extract them on every core (extract is const and thread-safe).
      std::vector<descry::AnyDescriptor::Value> values(c.frames.size());
      const unsigned workers = std::max(1u, std::thread::hardware_concurrency());
      std::vector<std::thread> pool;
      std::vector<std::exception_ptr> failed(workers);
      for (unsigned w = 0; w < workers; ++w)
        pool.emplace_back([&, w] {
          try {
            for (std::size_t k = w; k < c.frames.size(); k += workers) values[k] = d.extract(c.frames[k]);
          } catch (...) {
            failed[w] = std::current_exception();
          }
        });
      for (auto& t : pool) t.join();
      for (const auto& e : failed)
        if (e) std::rethrow_exception(e);
      extracted += values.size();
      matrices[name].push_back(
          descry::self_similarity_matrix(d, std::span<const descry::AnyDescriptor::Value>(values)));
    }
    const double rate = static_cast<double>(extracted) / seconds_since(t0);
    std::printf("%-8s %10.1f", name.c_str(), rate);
    summary << (first_desc ? "" : ",") << "\n    \"" << name << "\": {\"frames_per_second\": " << rate
            << ", \"auc\": {";
    first_desc = false;
    for (std::size_t k = 0; k < windows.size(); ++k) {
      const descry::BoxFilter filter{windows[k]};
      descry::RocAccumulator acc;
      std::vector<Eigen::MatrixXd> filtered;
      for (const auto& S : matrices[name]) filtered.push_back(filter.apply(S));
      const double s_max = descry::database_max_dissimilarity(filtered);
      for (std::size_t c = 0; c < clips.size(); ++c) {
        const Eigen::MatrixXd gt = filter.apply(clips[c].gt) / gt_max;
        descry::PairSelection sel;
        sel.upper_triangle = true;
        sel.exclude_band = 0;
        acc.add(descry::normalise_dissimilarity(filtered[c], s_max), descry::classify_similar(gt, gt_nu),
                sel);
      }
      const auto roc = acc.curve();
      std::printf("   %10.3f", roc.auc);
      summary << (k ? ", " : "") << "\"" << windows[k] << "\": " << roc.auc;
      std::ofstream csv(out / ("roc_" + name + "_nt" + std::to_string(windows[k]) + ".csv"));
      csv << "fpr,tpr\n";
      const auto r = roc.resampled(51);
      for (std::size_t i = 0; i < r.fpr.size(); ++i) csv << r.fpr[i] << "," << r.tpr[i] << "\n";
    }
    summary << "}}";
    std::printf("\n");
    for (std::size_t c = 0; c < clips.size(); ++c) {
      const std::string stem = name + "_p" + std::to_string(c / motions.size()) + "_" + clips[c].motion;
      descry::write_matrix_png(out / (stem + ".png"), matrices[name][c]);
      descry::write_npy(out / (stem + ".npy"), matrices[name][c]);
    }
  }
  summary << "\n  },\n";

  // 3. Application: the best transition from person 0's walk into their run (SHvr, N_t = 3).
  if (registry.contains("shvr")) {
    const auto d = registry.create("shvr");
    std::vector<descry::AnyDescriptor::Value> a, b;
    for (const auto& f : clips[0].frames) a.push_back(d.extract(f));
    for (const auto& f : clips[1].frames) b.push_back(d.extract(f));
    const Eigen::MatrixXd S = descry::BoxFilter{3}.apply(
        descry::similarity_matrix(d, std::span<const descry::AnyDescriptor::Value>(a),
                                  std::span<const descry::AnyDescriptor::Value>(b)));
    descry::TransitionOptions to;
    to.margin = 3;
    const auto best = descry::find_transitions(S, to).at(0);
    std::printf(
        "\nbest walk -> run transition (SHvr, N_t = 3): leave walk after frame %ld, enter run at %ld "
        "(dissimilarity %.4f; GT pose distance %.3f m)\n",
        static_cast<long>(best.i), static_cast<long>(best.j), best.cost,
        descry::synth::ground_truth_distance(clips[0].frames[best.i].V, clips[1].frames[best.j].V));
    descry::write_matrix_png(out / "transition_walk_run_shvr.png", S);
    summary << "  \"transition_walk_run\": {\"i\": " << best.i << ", \"j\": " << best.j
            << ", \"cost\": " << best.cost << "}\n";
  }
  summary << "}\n";
  std::printf("\nwrote %s (summary.json, matrices as PNG and .npy, ROC CSVs)\n", out.string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::cerr << "demo: error: " << e.what() << "\n";
  return 1;
}
