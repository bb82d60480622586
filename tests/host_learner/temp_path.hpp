#pragma once
// Unique scratch paths for file tests: <tmp>/mtrf_sac_<pid>_<test name>_<tag>, removed with
// their ".tmp" sibling on construction and destruction.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace mtrf::sac::testing {

class TempPath {
 public:
  explicit TempPath(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (std::filesystem::temp_directory_path() /
             ("mtrf_sac_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" +
              info->name() + "_" + tag))
                .string();
    remove();
  }
  ~TempPath() { remove(); }
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;
  const std::string& str() const { return path_; }

 private:
  void remove() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
    std::filesystem::remove(path_ + ".tmp", ec);
  }
  std::string path_;
};

}  // namespace mtrf::sac::testing
