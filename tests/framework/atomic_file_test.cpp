// Tests of write_file_atomically: whole files, no temporaries left, errors that say why.
#include "plexus/atomic_file.hpp"

#include <gtest/gtest.h>

#include "plexus/error.hpp"
#include "test_support.hpp"

namespace plexus {
namespace {

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  test::TempDir dir;
  const std::string text = "frame 0: 1\nframe 1: 2\n";
  write_file_atomically(dir.path() / "a.txt", text.data(), text.size(), "test");
  EXPECT_EQ(test::read_file(dir.path() / "a.txt"), text);
  write_file_atomically(dir.path() / "a.txt", "x", 1, "test");  // replaces it whole
  EXPECT_EQ(test::read_file(dir.path() / "a.txt"), "x");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "a.txt");
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, AFolderThatDoesNotExistIsAnErrorNamingWhoAndWhy) {
  test::TempDir dir;
  try {
    write_file_atomically(dir.path() / "missing" / "a.txt", "x", 1, "cloud_pcd");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("cloud_pcd: cannot create ", 0), 0u) << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "missing"));
}

}  // namespace
}  // namespace plexus
