// What a SIGINT or SIGTERM leaves (core/interrupt.hpp): every registered temporary is
// removed whatever its path's length up to PATH_MAX, a scratch folder goes with its
// contents, a child process started by run_program is ended with its process group,
// and the temporaries a child recorded are removed once it is gone. Each signal is
// raised in a death test's child process; the parent checks what is left.
#include <gtest/gtest.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "core/input_error.hpp"
#include "core/interrupt.hpp"
#include "core/safe_file.hpp"
#include "core/subprocess.hpp"

namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(TIDALFRAG_BINARY_DIR) / "test_output" / "interrupt" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void touch(const fs::path& p, const std::string& text = "half") { std::ofstream(p) << text; }

// A path of `length` bytes below `base` (names of at most 200 bytes).
fs::path path_of_length(const fs::path& base, std::size_t length) {
  fs::path p = base;
  while (p.native().size() + 201 < length) p /= std::string(200, 'd');
  p /= std::string(length - p.native().size() - 1, 'e');
  return p;
}

fs::path directory_of_length(const fs::path& base, std::size_t length) {
  const fs::path p = path_of_length(base, length);
  fs::create_directories(p);
  return p;
}

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] != 'Z';  // a zombie is dead
}

class Interrupt : public ::testing::Test {
 protected:
  // Re-executes the test binary for each death test: the child starts threads.
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

TEST_F(Interrupt, RemovesATemporaryWhosePathIsNearPathMax) {
  // The old table held paths below 4000 bytes only: a longer one was left while the
  // message said "nothing half-written left".
  const fs::path dir = directory_of_length(fresh("long"), PATH_MAX - 80);
  // A fixed name: the death test's child runs this body again ("threadsafe" style).
  const fs::path temporary = dir / "aggregate.h5.tmp~tidalfrag-1234-0123456789abcdef";
  ASSERT_GT(temporary.native().size(), 4000u);
  ASSERT_LT(temporary.native().size(), static_cast<std::size_t>(PATH_MAX));
  EXPECT_EXIT(
      {
        tidalfrag::install_interrupt_cleanup();
        touch(temporary);
        tidalfrag::TemporaryGuard guard(temporary);
        ::raise(SIGTERM);
      },
      ::testing::KilledBySignal(SIGTERM), "its temporary files removed");
  EXPECT_FALSE(fs::exists(temporary));
}

TEST_F(Interrupt, SaysSoWhenATemporaryCouldNotBeRegistered) {
  const fs::path dir = fresh("uncovered");
  EXPECT_EXIT(
      {
        tidalfrag::install_interrupt_cleanup();
        std::vector<tidalfrag::TemporaryGuard> guards;
        for (int i = 0; i < 65; ++i) guards.emplace_back(dir / ("t" + std::to_string(i)));
        ::raise(SIGINT);
      },
      ::testing::KilledBySignal(SIGINT), "could not be removed");
}

TEST_F(Interrupt, RemovesAScratchFolderWithItsContents) {
  const fs::path dir = fresh("scratch") / "tidalfrag_validate.abc123";
  fs::create_directories(dir / "sub" / "deeper");
  touch(dir / "a.yaml");
  touch(dir / "b.yaml.tmp~tidalfrag-1-0123456789abcdef");
  touch(dir / "sub" / "deeper" / "c.yaml");
  const fs::path outside = dir.parent_path() / "keep.txt";
  touch(outside, "mine");
  fs::create_symlink(outside, dir / "link_to_outside");
  EXPECT_EXIT(
      {
        tidalfrag::install_interrupt_cleanup();
        tidalfrag::ScratchFolderGuard guard(dir);
        ::raise(SIGINT);
      },
      ::testing::KilledBySignal(SIGINT), "interrupted \\(SIGINT\\)");
  EXPECT_FALSE(fs::exists(dir));
  std::ifstream in(outside);
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "mine");  // a link inside is removed, never followed
}

TEST_F(Interrupt, EndsTheChildAndItsProcessGroup) {
  const fs::path dir = fresh("child");
  const fs::path pids = dir / "pids";
  EXPECT_EXIT(
      {
        tidalfrag::install_interrupt_cleanup();
        std::thread waiting([&] {
          // The child and a grandchild in its group, both sleeping; both must go.
          tidalfrag::run_program({"/bin/sh", "-c", "sleep 300 & echo $$ $! > '" + pids.string() + ".part'; mv '" +
                                                       pids.string() + ".part' '" + pids.string() + "'; wait"},
                                 dir / "child.log");
        });
        while (!fs::exists(pids)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ::raise(SIGTERM);
        waiting.join();
      },
      ::testing::KilledBySignal(SIGTERM), "terminated \\(SIGTERM\\)");
  std::ifstream in(pids);
  pid_t child = 0, grandchild = 0;
  in >> child >> grandchild;
  ASSERT_GT(child, 0);
  ASSERT_GT(grandchild, 0);
  for (int i = 0; i < 200 && alive(grandchild); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(alive(child));
  EXPECT_FALSE(alive(grandchild));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp~tidalfrag-"), std::string::npos) << e.path();
}

TEST(RecordedTemporaries, OnlyThoseOfTheChildAreRemoved) {
  const fs::path dir = fresh("recorded");
  fs::create_directories(dir / "plots");
  const std::string mine = "plots/a.png.tmp~tidalfrag-4000001-0123456789abcdef";
  const std::string other = "plots/b.png.tmp~tidalfrag-4000002-0123456789abcdef";
  const std::string users = "plots/thesis.png.tmp-4000001";
  for (const auto& f : {mine, other, users}) touch(dir / f);
  touch(dir.parent_path() / "victim.png.tmp~tidalfrag-4000001-0123456789abcdef", "mine");
  {
    tidalfrag::TemporaryRecord record(dir);
    std::ofstream(tidalfrag::TemporaryRecord::record_path(dir), std::ios::app)
        << mine << "\n" << other << "\n" << users << "\n../victim.png.tmp~tidalfrag-4000001-0123456789abcdef\n";
    tidalfrag::remove_recorded_temporaries_of(4000001);
  }
  EXPECT_FALSE(fs::exists(dir / mine));
  EXPECT_TRUE(fs::exists(dir / other));
  EXPECT_TRUE(fs::exists(dir / users));
  EXPECT_TRUE(fs::exists(dir.parent_path() / "victim.png.tmp~tidalfrag-4000001-0123456789abcdef"));
}

TEST(PathLength, ATooLongOutputFolderIsRefusedBeforeAnythingIsWritten) {
  const fs::path base = fresh("too_long");
  const std::size_t below = 128;
  const std::size_t limit = PATH_MAX - 1 - below;
  const fs::path ok = path_of_length(base / "ok", limit);
  EXPECT_EQ(ok.native().size(), limit);
  EXPECT_NO_THROW(tidalfrag::check_path_length(ok, below));
  const fs::path long_one = ok.native() + "y";
  try {
    tidalfrag::check_path_length(long_one, below);
    ADD_FAILURE() << "no error for a path of " << long_one.native().size() << " bytes";
  } catch (const tidalfrag::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too long a path"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing was written"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(base / "ok"));  // the check creates nothing
  EXPECT_THROW(tidalfrag::check_path_length(base / std::string(NAME_MAX + 1, 'n'), below), tidalfrag::InputError);
}

TEST(PathLength, ATemporaryPastNameMaxIsAClearError) {
  const fs::path dir = fresh("name_max");
  const fs::path target = dir / (std::string(NAME_MAX - 10, 'n') + ".yaml");  // fits; its temporary does not
  try {
    tidalfrag::replace_file_atomically(target, "x");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("too long"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("writable"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
