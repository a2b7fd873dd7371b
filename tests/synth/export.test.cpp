// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/io/read_mesh.hpp>
#include <descry/synth/export.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

using namespace descry;
using namespace descry::synth;

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("descry_synth_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  return d;
}
PersonModel small_model(int i) {
  PersonModelOptions o;
  o.vertices = 200;
  o.mesh.max_cell = 0.03;
  o.mesh.oversampling = 1;
  o.mesh.relax_iterations = 1;
  return make_person_model(person(i), o);
}
}  // namespace

TEST_SUITE("synth") {
  TEST_CASE("same seed, byte-identical files; manifest and frames read back") {
    const auto d1 = temp_dir("a"), d2 = temp_dir("b");
    for (const auto& d : {d1, d2}) {
      // Everything regenerated from scratch for each copy.
      const PersonModel m = small_model(5);
      const Sequence s = make_sequence(m, "run", {.frames = 4});
      write_sequence(s, {5, person(5), 1, ".off"}, d);
    }
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(d1)) {
      ++files;
      const auto other = d2 / e.path().filename();
      REQUIRE(std::filesystem::exists(other));
      CHECK(slurp(e.path()) == slurp(other));
    }
    CHECK(files == 5);  // 4 frames + sequence.json
    CHECK(std::filesystem::exists(d1 / "frame_0003.off"));
    const EigenMesh f = read_mesh(d1 / "frame_0002.off");
    CHECK(num_vertices(f) == 200);
    CHECK(surface_topology(f).is_sphere());
    const std::string j = slurp(d1 / "sequence.json");
    CHECK(j.find("\"motion\": \"run\"") != std::string::npos);
    CHECK(j.find("\"distance\": [") != std::string::npos);
    CHECK(j.find("\"joint_names\": [\"pelvis\"") != std::string::npos);
    std::filesystem::remove_all(d1);
    std::filesystem::remove_all(d2);
  }

  TEST_CASE("frame names sort in frame order") {
    CHECK(frame_file_name(7, 100, ".off") == "frame_0007.off");
    CHECK(frame_file_name(12, 100, ".obj") == "frame_0012.obj");
    CHECK(frame_file_name(9, 20000, ".off") < frame_file_name(10, 20000, ".off"));
    CHECK_THROWS_AS(write_sequence(Sequence{}, {0, person(0), 1, ".stl"}, temp_dir("x")), InvalidArgument);
  }
}
