// The gate every outside file passes (input_file.h), the PLY layout check, and the
// atomic writer's refusal of non-regular targets.
#include "core/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/ply_layout.h"
#include "support/scratch.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_dir();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  fs::path dir_;
};

// The message of the InputError `f` throws ("" when it does not throw).
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(InputFileTest, ReadsARegularFileWhole) {
  const std::string p = write("a.txt", std::string("x\0y", 3));
  EXPECT_EQ(read_input_file(p), std::string("x\0y", 3));
  EXPECT_EQ(check_input_file(p), 3u);
}

TEST_F(InputFileTest, RefusesWhatIsNotARegularFileNamingWhatItIs) {
  fs::create_directories(path("models_info.json"));
  EXPECT_NE(error_of([&] { read_input_file(path("models_info.json")); }).find("is a directory"), std::string::npos);
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  // A FIFO without a writer would block a plain open forever.
  EXPECT_NE(error_of([&] { read_input_file(path("fifo")); }).find("a FIFO"), std::string::npos);
  fs::create_symlink("/dev/zero", path("endless.pcd"));
  EXPECT_NE(error_of([&] { read_input_file(path("endless.pcd")); }).find("character device"), std::string::npos);
  fs::create_symlink(path("loop_b"), path("loop_a"));
  fs::create_symlink(path("loop_a"), path("loop_b"));
  EXPECT_NE(error_of([&] { read_input_file(path("loop_a")); }).find("symlink loop"), std::string::npos);
  const std::string missing = error_of([&] { read_input_file(path("missing.yaml")); });
  EXPECT_NE(missing.find(path("missing.yaml")), std::string::npos);
  EXPECT_NE(missing.find("no such file"), std::string::npos);
}

TEST_F(InputFileTest, RefusesAFileLargerThanItsKindMayBe) {
  const std::string p = write("big.yaml", std::string(2000, 'x'));
  EXPECT_NE(error_of([&] { read_input_file(p, 1000); }).find("more than the 1000 bytes"), std::string::npos);
  EXPECT_EQ(read_input_file(p, 2000).size(), 2000u);
}

TEST_F(InputFileTest, AtomicWriterWritesThroughASymlinkAndRefusesFifosAndDirectories) {
  const std::string real = write("real.json", "old");
  fs::create_symlink(real, path("link.json"));
  write_file_atomically(path("link.json"), "new");
  EXPECT_TRUE(fs::is_symlink(path("link.json")));
  EXPECT_EQ(read_input_file(real), "new");
  ASSERT_EQ(::mkfifo(path("out.fifo").c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { write_file_atomically(path("out.fifo"), "x"); }).find("a FIFO"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(path("out.fifo")));  // left as it was
  fs::create_directories(path("out_dir"));
  EXPECT_NE(error_of([&] { write_file_atomically(path("out_dir"), "x"); }).find("a directory"), std::string::npos);
  EXPECT_TRUE(fs::is_directory(path("out_dir")));
}

// --- PLY layout ----------------------------------------------------------------------

std::string tetra_ascii(const std::string& first_face = "3 0 2 1") {
  return "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n" +
         first_face + "\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

TEST(PlyLayout, ReadsAValidMesh) {
  const PlyLayout ply = check_ply("t.ply", tetra_ascii());
  EXPECT_EQ(ply.vertices, 4u);
  EXPECT_EQ(ply.faces, 4u);
}

TEST(PlyLayout, FaceIndexOutOfRangeNamesTheFaceAndLine) {
  const std::string msg = error_of([] { check_ply("t.ply", tetra_ascii("4 0 1 2 99999")); });
  EXPECT_NE(msg.find("t.ply: line 14"), std::string::npos) << msg;
  EXPECT_NE(msg.find("face 0: vertex index 99999 out of range"), std::string::npos) << msg;
}

TEST(PlyLayout, BinaryFaceIndexOutOfRangeIsRefused) {
  std::string b = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  b += std::string(36, '\0');
  const unsigned char face[13] = {3, 0, 0, 0, 0, 1, 0, 0, 0, 0x9f, 0x86, 0x01, 0};  // 0, 1, 99999
  b.append(reinterpret_cast<const char*>(face), sizeof face);
  EXPECT_NE(error_of([&] { check_ply("b.ply", b); }).find("vertex index 99999 out of range"), std::string::npos);
}

TEST(PlyLayout, HeaderThatLiesAboutCountsOrFormatIsRefused) {
  // Two billion vertices in a 200-byte file: refused before anything is allocated.
  std::string bomb = tetra_ascii();
  bomb.replace(bomb.find("vertex 4"), 8, "vertex 2147483648");
  EXPECT_NE(error_of([&] { check_ply("b.ply", bomb); }).find("is not a count this"), std::string::npos);
  // Fewer vertices in the body than declared.
  std::string truncated = tetra_ascii();
  truncated.resize(truncated.find("3 1 2 3"));
  EXPECT_NE(error_of([&] { check_ply("t.ply", truncated); }).find("fewer items than the header declares"),
            std::string::npos);
  // An ascii body under a binary header: the numbers do not add up to the bytes.
  std::string lying = tetra_ascii();
  lying.replace(lying.find("ascii"), 5, "binary_little_endian");
  EXPECT_NE(error_of([&] { check_ply("l.ply", lying); }), "");
  // Data after the last element.
  EXPECT_NE(error_of([&] { check_ply("t.ply", tetra_ascii() + "0 0 0\n"); }).find("after the last element"),
            std::string::npos);
}

}  // namespace
}  // namespace binpick
