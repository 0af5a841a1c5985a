// Temporary files of the running test: a directory of its own, named for the test and the
// process, removed with what it holds when the test passes (kept for a look when it fails).
// ctest -j runs the tests as parallel processes and other builds on the machine share the
// temporary directory, so no two tests, and no two runs of one test, may share a file.
#ifndef OMNIPARA_TESTS_TEMP_DIR_HPP
#define OMNIPARA_TESTS_TEMP_DIR_HPP

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

#include <gtest/gtest.h>

namespace omnipara_test {

namespace temp_dir_detail {

inline std::string directoryOf(const ::testing::TestInfo& test)
{
    return ::testing::TempDir() + "/omnipara_" + test.test_suite_name() + "." + test.name() +
           "_" + std::to_string(::getpid());
}

class RemoveWhenPassed : public ::testing::EmptyTestEventListener
{
    void OnTestEnd(const ::testing::TestInfo& test) override
    {
        if (test.result()->Passed())
        {
            std::error_code ignored;
            std::filesystem::remove_all(directoryOf(test), ignored);
        }
    }
};

// Registered once per program, before main, whichever test file includes this header first.
inline const bool kRegistered =
        (::testing::UnitTest::GetInstance()->listeners().Append(new RemoveWhenPassed), true);

}  // namespace temp_dir_detail

/// A path named `name` in the running test's own directory, which this creates.
inline std::string tempPath(const std::string& name)
{
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string directory = temp_dir_detail::directoryOf(*test);
    std::filesystem::create_directories(directory);
    return directory + "/" + name;
}

}  // namespace omnipara_test

#endif  // OMNIPARA_TESTS_TEMP_DIR_HPP
