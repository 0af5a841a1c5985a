// Running the samples from the tests: a program of the build's bin/ (or any shell command) with
// its stdout and stderr captured in the running test's own directory (temp_dir.hpp), and the
// check of the samples' one-line errors.
#ifndef OMNIPARA_TESTS_SAMPLE_RUN_HPP
#define OMNIPARA_TESTS_SAMPLE_RUN_HPP

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace omnipara_test {

struct SampleRun
{
    int status;  ///< the exit status, or -1 if the program did not exit normally
    std::string out, err;
};

/// The whole content of a file ("" if it cannot be read).
inline std::string slurp(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs a shell command, its stdin empty, its stdout and stderr captured.
inline SampleRun runCommand(const std::string& command)
{
    const std::string out = tempPath("stdout.txt"), err = tempPath("stderr.txt");
    const std::string redirected = command + " >" + out + " 2>" + err + " </dev/null";
    const int status = std::system(redirected.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

/// Runs the sample `name` of the build's bin/ with the given arguments.
inline SampleRun runSample(const std::string& name, const std::string& args)
{
    return runCommand(std::string(OMNIPARA_SAMPLES_DIR) + "/" + name + " " + args);
}

/// The samples' contract for bad input: a non-zero exit and one line on stderr that says what.
inline void expectOneLineError(const SampleRun& run, const std::string& what)
{
    EXPECT_NE(run.status, 0);
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(what), std::string::npos) << run.err;
}

}  // namespace omnipara_test

#endif  // OMNIPARA_TESTS_SAMPLE_RUN_HPP
